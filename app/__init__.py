"""The user interfaces of EMD Suspension Lab, in three rooms that share only `plots.py`:

* :mod:`app.cli` — the `emd-lab` command;
* :mod:`app.dashboard` — the browser dashboard (`emd-lab serve`);
* :mod:`app.paper` — the paper's figures and claims report (`emd-lab reproduce`, Paper tab).

The physics lives in :mod:`model`; nothing here computes it.
"""
