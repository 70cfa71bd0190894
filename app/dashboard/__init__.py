"""The dashboard room: the viser web app of ``emd-lab serve``, one session per browser tab.

``server.py`` runs viser and makes a ``session.py`` :class:`ClientSession` per tab. A
session wires the tab's ``controls.py`` (a factory of typed handles, and the controls ↔
scenario conversion) and ``layout.py`` (panels, plots) to a coalescing ``worker.py`` that runs
``pipeline.py`` (the model calls, no GUI) and to an ``animator.py`` thread that draws the 3D
``scene.py`` (its meshes and frames from ``geometry.py``). ``figures.py`` turns results into
plotly figures, ``files.py`` handles downloads and uploads, ``paper_tab.py`` the Paper tab
and ``about.py`` the About tab's text.
"""
