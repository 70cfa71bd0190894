"""The command-line room: ``emd-lab freq | sim | reproduce | serve``.

``main.py`` builds the parser and maps :class:`common.UsageError` to exit status 2;
``common.py`` holds what the commands share (number parsing, ``--set``/``--speed``/
``--scenario``); one module per command (``freq.py``, ``sim.py``, ``reproduce.py``) registers
its options and runs it. ``serve`` starts :mod:`app.dashboard`.
"""
