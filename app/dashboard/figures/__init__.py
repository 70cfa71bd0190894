"""What the page shows of a result, as pure functions of the computed outputs: the Bode, PSD,
E(t) and energy-flow figures (``bode.py``, ``psd.py``, ``voltage.py``, ``energy.py`` with
``plot_style.py``) and the metrics readout (``readout.py``)."""
