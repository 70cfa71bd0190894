"""The physics of the EMD quarter car (MODEL.md); no GUI, plotting or engine imports.

* parameters and inputs: ``params.py`` (Table 1), ``road.py`` (road PSDs, Eq. 11),
  ``road_profile.py`` (ISO 8608 synthesis, CSV import with plausibility bounds),
  ``event_roads.py`` (bump, pothole, step, sine), ``numbers.py`` (numbers from text),
  ``scenario.py`` (the one description of a run, and its JSON file);
* frequency domain: ``transfer.py`` (H1–H3 of Section 2, Eq. 1–9), ``transfer_modified.py``
  (the modified model at E = 0, MODEL.md §2b), ``freq_models.py`` and ``freq_grids.py`` (which
  model, on which grids), ``weighting.py`` (ISO 2631-1 W_k, comfort bands), ``spectral.py``
  (PSDs of Eq. 10, ride index, PSD peaks, the sweeps of Figs. 4–9);
* time domain: ``controllers.py`` (Eq. 17–19 and their labels), ``simulation.py``
  (Eq. 12–16) with its compiled loop ``sim_kernel.py``, ``sim_steps.py`` (right-hand side,
  ETDRK4 step) and ``switching.py`` (switches located inside the step); ``sim_metrics.py``
  (RI, MST, MTD, energies, Welch PSDs), ``decimation.py``, ``estimate.py`` (Ĥ and coherence of
  a run), ``convergence.py`` (a rerun at half the step), ``timeseries.py`` (the time-series
  table and CSV writer);
* the paper: ``paper.py`` (its experiments) and ``claims.py`` with ``claims_freq.py``,
  ``claims_time.py`` and ``claims_stats.py`` (verdicts on C1–C10 with 95 % intervals);
* design studies (MODEL.md §5): ``study.py``, ``study_runs.py``, ``study_results.py``,
  ``objectives.py``, ``pareto.py``;
* ``facts.py``: the numbers the dashboard's text quotes, computed from the model.

Import the modules themselves (``from model.scenario import Scenario``); this package file
imports nothing, so importing one module never runs the others.
"""
