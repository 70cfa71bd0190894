"""The tab's spine: the server (``server.py``, ``viser_fixes.py``), one session per browser tab
(``session.py``), its layout (``layout.py``), the coalescing worker (``worker.py``) that runs
the staged recompute (``stages.py``), and the one writer of the page (``page.py``) with the
plan of what to send (``plan.py``)."""
