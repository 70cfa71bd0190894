"""The user interfaces of EMD Suspension Lab, in rooms on top of :mod:`model`:

* :mod:`app.cli` — the ``emd-lab`` command (``serve`` starts the dashboard);
* :mod:`app.dashboard` — the browser dashboard, one session per tab;
* :mod:`app.paper` — the paper's figures and claims report (``emd-lab reproduce``, the
  dashboard's Paper tab);
* :mod:`app.explore` — design studies on a Dask cluster (``emd-lab explore``, the Explore tab).

``plots.py`` is the plotly plumbing the dashboard and the paper figures share. Nothing here
computes physics: every number comes from :mod:`model`.
"""
