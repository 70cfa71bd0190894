"""What a tab computes, with no GUI: the model calls (``pipeline.py``), the tab's cache of
reduced runs (``cache.py``), the server's simulation budget (``budget.py``), the pin's runs
(``comparison.py``) and which laws the dashboard simulates (``laws.py``)."""
