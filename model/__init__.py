"""Physics of the EMD quarter car: parameters, roads, transfer functions, metrics, simulation.

This package imports no GUI or plotting library.
"""

from model.params import PARAM_UNITS, SuspensionParams
from model.road import ISO_CLASSES, ROAD_NAMES, RoadSpectrum, road_spectrum
from model.spectral import FrequencyPanel, SweepResult, frequency_panel, ride_index, sweep
from model.transfer import frequency_response, transfer_functions

__all__ = [
    "ISO_CLASSES",
    "PARAM_UNITS",
    "ROAD_NAMES",
    "FrequencyPanel",
    "RoadSpectrum",
    "SuspensionParams",
    "SweepResult",
    "frequency_panel",
    "frequency_response",
    "ride_index",
    "road_spectrum",
    "sweep",
    "transfer_functions",
]
