"""Metrics of a time-domain simulation (paper Figs. 13–18 and docs/model.md §3): RI, MST, MTD,
their r.m.s. counterparts, the mean power absorbed by the EMD, E, energies, PSDs.

Every metric over time is taken after a settling time ``settle_s`` that the caller gives (the
scenario's default: 1 s on synthesised roads, 0 s on event and loaded roads).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy import signal

from model.frequency.weighting import wk_filter
from model.timedomain.decimation import decimate_for_spectra
from model.timedomain.simulate import SimulationResult

__all__ = [
    "SimulationMetrics",
    "METRIC_KEYS",
    "WelchPsds",
    "simulation_metrics",
    "welch_psds",
    "welch_from_series",
    "spectra_series",
    "SPECTRA_SERIES",
    "settle_index",
]


@dataclass(frozen=True)
class SimulationMetrics:
    """Scalar results of one simulation (SI units).

    Attributes
    ----------
    ride_index_m_s2 : float
        RI: r.m.s. of the W_k-weighted body acceleration after the settling time (ISO 2631-1).
    max_suspension_travel_m : float
        MST = max |z_s − z_u| after the settling time [m].
    max_tyre_deflection_m : float
        MTD = max |z_u − z_g| after the settling time [m].
    rms_suspension_travel_m : float
        r.m.s. of z_s − z_u after the settling time [m].
    rms_tyre_deflection_m : float
        r.m.s. of z_u − z_g after the settling time [m] (× k_t: the r.m.s. dynamic tyre load).
    mean_power_w : float
        Mean power absorbed by the EMD after the settling time [W]:
        (∫Φ i ż_sE dt + ∫c_e ż_sE² dt) / window, from the cumulative energies.
    capacitor_voltage_final_v : float
        E at the end [V].
    energy_mechanical_in_j, energy_resistor_j, energy_friction_j, energy_capacitor_j : float
        Totals at the end [J]: ∫Φ i ż_sE dt, ∫R i² dt, ∫c_e ż_sE² dt, ½ c_cap E².
    energy_balance_error : float
        Relative closing error of the circuit's energy balance.
    settle_s, duration_s : float
        Settling time excluded from the metrics over time and the record length [s].
    time_step_s : float
        Integration step of the run [s].
    """

    ride_index_m_s2: float
    max_suspension_travel_m: float
    max_tyre_deflection_m: float
    rms_suspension_travel_m: float
    rms_tyre_deflection_m: float
    mean_power_w: float
    capacitor_voltage_final_v: float
    energy_mechanical_in_j: float
    energy_resistor_j: float
    energy_friction_j: float
    energy_capacitor_j: float
    energy_balance_error: float
    settle_s: float
    duration_s: float
    time_step_s: float

    def as_dict(self) -> dict[str, float]:
        """The metrics by their ``emd-lab sim --json`` keys (SI units, as the names say)."""
        return dataclasses.asdict(self)


METRIC_KEYS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(SimulationMetrics))
"""Keys of :meth:`SimulationMetrics.as_dict` (and of ``emd-lab sim --json``)."""


@dataclass(frozen=True)
class WelchPsds:
    """One-sided Welch PSDs per Hz of a simulation after the settling time.

    Attributes
    ----------
    freq_hz : ndarray
    body_acc : ndarray
        Body acceleration [(m/s²)²/Hz] (Fig. 17).
    current : ndarray
        Coil current [A²/Hz] (Fig. 18).
    suspension_travel, tyre_deflection : ndarray
        [m²/Hz].
    road_input : ndarray
        Road input z_g(t) met by the tyre [m²/Hz] (compare Eq. 11 with G(f) = 2π G(ω)).
    """

    freq_hz: NDArray[np.float64]
    body_acc: NDArray[np.float64]
    current: NDArray[np.float64]
    suspension_travel: NDArray[np.float64]
    tyre_deflection: NDArray[np.float64]
    road_input: NDArray[np.float64]


def settle_index(result: SimulationResult, settle_s: float) -> int:
    """Index of the first sample at or after ``settle_s`` [s].

    Raises
    ------
    ValueError
        If ``settle_s`` is negative, not finite, or leaves less than 0.5 s of record.
    """
    duration = float(result.time_s[-1])
    # (the record's last time is n·h, which may fall a rounding short of the duration asked)
    if not (np.isfinite(settle_s) and 0.0 <= settle_s <= duration - 0.5 + 1e-9 * duration):
        raise ValueError(
            f"settle = {settle_s!r} s is out of range: allowed 0 … {max(duration - 0.5, 0):g} s "
            f"(duration − 0.5 s) for a {duration:g} s record"
        )
    return int(np.searchsorted(result.time_s, settle_s - 1e-12))


def _rms(x: NDArray[np.float64]) -> float:
    return float(np.sqrt(np.mean(x**2)))


def simulation_metrics(result: SimulationResult, settle_s: float) -> SimulationMetrics:
    """RI, MST, MTD, their r.m.s. counterparts, the mean power, the final capacitor voltage and
    the energy totals of ``result``, over the record after ``settle_s`` [s].

    The W_k filter (ISO 2631-1) runs over the whole record from rest; only its output after
    ``settle_s`` enters the r.m.s., so the filter's own transient is excluded too. The mean
    power is the difference of the cumulative energies ∫Φ i ż_sE dt and ∫c_e ż_sE² dt over the
    window divided by its length (exact for the integrated energies).

    Raises
    ------
    ValueError
        For a settling time out of range (:func:`settle_index`).
    """
    k = settle_index(result, settle_s)
    fs = 1.0 / result.time_step_s
    weighted = wk_filter(result.body_acc_m_s2, fs)[k:]
    travel = result.suspension_travel_m[k:]
    tyre = result.tyre_deflection_m[k:]
    window = float(result.time_s[-1] - result.time_s[k])
    absorbed = (
        result.energy_mechanical_in_j[-1]
        - result.energy_mechanical_in_j[k]
        + result.energy_friction_j[-1]
        - result.energy_friction_j[k]
    )
    return SimulationMetrics(
        ride_index_m_s2=_rms(weighted),
        max_suspension_travel_m=float(np.max(np.abs(travel))),
        max_tyre_deflection_m=float(np.max(np.abs(tyre))),
        rms_suspension_travel_m=_rms(travel),
        rms_tyre_deflection_m=_rms(tyre),
        mean_power_w=float(absorbed) / window,
        capacitor_voltage_final_v=float(result.capacitor_v[-1]),
        energy_mechanical_in_j=float(result.energy_mechanical_in_j[-1]),
        energy_resistor_j=float(result.energy_resistor_j[-1]),
        energy_friction_j=float(result.energy_friction_j[-1]),
        energy_capacitor_j=float(result.energy_capacitor_j[-1]),
        energy_balance_error=result.energy_balance_error,
        settle_s=float(result.time_s[k]),
        duration_s=float(result.time_s[-1]),
        time_step_s=float(result.time_step_s),
    )


SPECTRA_SERIES: tuple[str, ...] = (
    "zg_m",
    "body_acc_m_s2",
    "suspension_travel_m",
    "tyre_deflection_m",
    "current_a",
)
"""The histories Welch PSDs and estimated responses are taken of, in this order."""


def spectra_series(result: SimulationResult, settle_s: float) -> tuple[NDArray[np.float64], float]:
    """The :data:`SPECTRA_SERIES` of ``result`` after ``settle_s``, decimated to ≥ 500 Hz.

    Returns (array of shape (5, m), sample rate [Hz]); see
    :func:`model.timedomain.decimation.decimate_for_spectra`.
    """
    k = settle_index(result, settle_s)
    histories = [getattr(result, name) for name in SPECTRA_SERIES]
    return decimate_for_spectra(histories, result.time_step_s, k)


def welch_from_series(
    series: NDArray[np.float64], fs_hz: float, segment_s: float = 4.0
) -> WelchPsds:
    """Welch PSDs per Hz of decimated :data:`SPECTRA_SERIES` (see :func:`welch_psds`)."""
    nperseg = min(series.shape[-1], int(segment_s * fs_hz))
    f, pxx = signal.welch(series, fs=fs_hz, nperseg=nperseg, axis=-1)
    return WelchPsds(
        freq_hz=f,
        road_input=pxx[0],
        body_acc=pxx[1],
        suspension_travel=pxx[2],
        tyre_deflection=pxx[3],
        current=pxx[4],
    )


def welch_psds(result: SimulationResult, settle_s: float, segment_s: float = 4.0) -> WelchPsds:
    """Welch PSDs (Hann window, 50 % overlap, ``segment_s`` [s] segments) after ``settle_s``.

    The record is first decimated to ≥ 500 Hz with an anti-alias filter
    (:func:`spectra_series`) so the PSDs cover 0–250 Hz at little cost. See scipy.signal.welch.
    """
    return welch_from_series(*spectra_series(result, settle_s), segment_s=segment_s)
