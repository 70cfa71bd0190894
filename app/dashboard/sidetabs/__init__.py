"""The side tabs of the right-hand panel: Paper (``paper.py``), Explore (``explore.py``),
Strategies (``strategies.py`` with ``strategies_view.py``), About (``about.py``); and the
background job of the two study tabs (``engine_job.py``)."""
