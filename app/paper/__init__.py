"""The paper room: the paper's experiments (:mod:`model.paper`) as figures and a claims report.

``figures.py`` turns experiment tables into neutral figure specs and renders them (plotly for
HTML and the dashboard, matplotlib for PNG); ``report.py`` writes everything ``emd-lab
reproduce`` produces and formats the claims table; ``data.py`` computes the results once per
dashboard server, in the background, for the Paper tab.
"""
