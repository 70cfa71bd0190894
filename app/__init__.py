"""The user interfaces of EMD Suspension Lab, in three rooms on top of :mod:`model`:

* :mod:`app.cli` — the ``emd-lab`` command (``serve`` starts the dashboard);
* :mod:`app.dashboard` — the browser dashboard, one session per tab;
* :mod:`app.paper` — the paper's figures and claims report (``emd-lab reproduce``, the
  dashboard's Paper tab).

``plots.py`` is the plotly plumbing the dashboard and the paper figures share. Nothing here
computes physics: every number comes from :mod:`model`.
"""
