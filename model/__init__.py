"""The physics of the EMD quarter car (MODEL.md); no GUI, plotting or engine imports.

* parameters and inputs: ``params.py`` (Table 1), ``road.py`` (road PSDs, Eq. 11),
  ``road_profile.py`` (ISO 8608 synthesis, CSV import with plausibility bounds),
  ``scenario.py`` (the one description of a run, and its JSON file);
* frequency domain: ``transfer.py`` (H1–H3 of Section 2, Eq. 1–9), ``weighting.py``
  (ISO 2631-1 W_k, comfort bands), ``spectral.py`` (PSDs of Eq. 10, ride index, PSD peaks,
  the sweeps of Figs. 4–9);
* time domain: ``controllers.py`` (Eq. 17–19 and their labels), ``simulation.py``
  (Eq. 12–16, compiled integrator), ``sim_metrics.py`` (RI, MST, MTD, energies, Welch PSDs),
  ``timeseries.py`` (the time-series table and CSV writer);
* the paper: ``paper.py`` (its experiments) and ``claims.py`` (verdicts on C1–C10).

Import the modules themselves (``from model.scenario import Scenario``); this package file
imports nothing, so importing one module never runs the others.
"""
