"""The command-line room: ``emd-lab freq | sim | reproduce | explore | serve``.

``main.py`` builds the parser and maps :class:`common.UsageError` to exit status 2;
``common.py`` holds what the commands share (number parsing, ``--set``/``--speed``/
``--scenario``); one module per command (``freq.py``, ``sim.py``, ``reproduce.py``,
``explore.py``) registers its options and runs it. ``serve`` starts :mod:`app.dashboard`;
``explore`` runs on :mod:`app.explore`.
"""
