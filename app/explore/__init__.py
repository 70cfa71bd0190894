"""The explore room: design studies (docs/model.md §5) run on a Dask cluster.

The physics and the bookkeeping are in :mod:`model` (``study.py``: definition, sampling and
road seeds; ``study_runs.py``: the runs and how a batch is simulated; ``study_results.py``:
means, 95 % intervals and tables; ``pareto.py``: the non-dominated set; ``objectives.py``).
Here: ``engine.py`` (the cluster — embedded ``LocalCluster`` or an existing scheduler — batches
as tasks, progress, cancel), ``search.py`` (NSGA-II of pymoo over the same objectives, a
generation per round on the same engine), ``figures.py`` (the Pareto scatter plots, plain
plotly.js dicts) and ``output.py`` (``designs``/``runs`` as CSV and Parquet, ``pareto.html``).
``emd-lab explore`` (:mod:`app.cli.explore`) and the dashboard's Explore tab
(:mod:`app.dashboard.sidetabs.explore`) drive them.
"""
