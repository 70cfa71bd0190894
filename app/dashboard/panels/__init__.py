"""The main panel's components, each building its widgets beside its callbacks: the control
specifications (``specs.py``), the model's controls and their conversion to a scenario
(``controls.py``, ``model_panel.py``), the files (``files.py``), the animation's and the pin's
controls (``animation_panel.py``, ``pin_panel.py``)."""
