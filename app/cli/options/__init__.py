"""The options of every ``emd-lab`` command: one module per command, each with
``register(sub)`` adding its sub-parser and its ``--help`` texts.

Every start of ``emd-lab`` imports all of them (``emd-lab --help`` lists the commands), so
they import only light modules: the standard library, :mod:`app.cli.arguments` and modules
that load neither numba nor SciPy's ``signal`` and ``stats`` nor ``control``, nor Dask,
distributed, pymoo, viser, plotly, matplotlib or tqdm (``tests/test_cli_startup.py`` checks).
Constants the help texts quote live in such modules: :mod:`model.defaults`,
:mod:`model.timedomain.laws.registry`, :mod:`model.paper.plan`, :mod:`app.explore.settings`,
:mod:`model.params`, :mod:`model.roads.spectrum`, … A constant that lives in a heavy module is
moved to a light one, which the heavy module imports. What runs a command lives in its handler
module, ``app/cli/<command>.py``; see :mod:`app.cli.commands`.
"""
