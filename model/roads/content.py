"""The finest content of a loaded road profile, from its spectrum (docs/model.md §3.4).

A profiler or an accelerometer samples far finer (1 mm, 20 kHz) than the road's content, so a
loaded profile's finest feature is not its sample spacing but the shortest wavelength (the
shortest period, on a time profile) that still carries :data:`CONTENT_SHARE` of its slope
(elevation-rate) variance:

1. the profile is resampled on a uniform grid of its median sample spacing d (the span divided
   evenly) with the linear interpolation the run itself uses;
2. its slope s_k = (z_{k+1} − z_k)/d [-] (the elevation rate [m/s] of a time profile), the
   slope of the road the run drives, less its mean (a constant grade is nothing to resolve);
3. the slope's spectrum — the discrete form of (2πn)²·G(n) of the elevation PSD G — as the sum
   of Hann-windowed periodograms of half-overlapping segments of :data:`SEGMENT_SAMPLES` (fewer
   on a short profile), the profile continued beyond each end by its point reflection so that
   every sample weighs in two segments (Welch);
4. its cumulative share C(n) from the longest wavelengths up: the feature is 1/n* where C first
   reaches :data:`CONTENT_SHARE` (linear within a frequency bin, at most the grid's Nyquist
   frequency, so that white noise gives twice the spacing, as the samples themselves would).

A profile without slope content (constant, or a constant grade: its slope fluctuates by less
than rounding) has nothing to resolve (None). A profile so irregularly sampled that the grid
would hold over :data:`MAX_GRID_FACTOR` times its samples falls back to twice its median
spacing, the shortest wavelength its samples represent.

The share was chosen by measurement (docs/model.md §3.4, tests/test_road_content.py): an ISO
8608 road interpolated linearly from 2 cm onto 1 mm, 5 mm or 20 kHz keeps 99.5 % of its slope
variance inside its band (the rest is the interpolation's kinks) and runs at every law's
default step within 0.5 % of a converged run; 99.9 % would take those kinks for content and
refine the step 4–8 times for nothing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import NDArray

from model.limits import RoadFeature

__all__ = [
    "CONTENT_SHARE",
    "SEGMENT_SAMPLES",
    "MAX_GRID_FACTOR",
    "SlopeSpectrum",
    "slope_spectrum",
    "share_frequency",
    "content_finest_feature",
]

CONTENT_SHARE = 0.99
"""Share of the slope (elevation-rate) variance the finest feature must still carry."""
SEGMENT_SAMPLES = 1 << 16
"""Slopes per segment of the spectrum (at most; a profile with fewer takes a power of two)."""
MAX_GRID_FACTOR = 4
"""Largest ratio of uniform grid points to samples before the spacing rule is used instead."""
_ROUNDING = 64 * np.finfo(float).eps
"""Relative rounding of an elevation below which a slope fluctuation is no content."""
_SLOPE_FLOOR = 1e-12
"""Slope r.m.s. [-] (elevation rate [m/s]) below which a profile has no content at all."""


@dataclass(frozen=True)
class SlopeSpectrum:
    """The slope spectrum of a profile on its uniform grid (steps 1–3 of the module docstring).

    Attributes
    ----------
    frequency : ndarray
        Bin centres [cycles/m] of a distance profile, [Hz] of a time profile.
    power : ndarray
        Slope power per bin (Welch sums; only the shares matter).
    spacing : float
        The grid's spacing d [m] or [s].
    rms : float
        R.m.s. of the slope less its mean [-] or [m/s].
    """

    frequency: NDArray[np.float64]
    power: NDArray[np.float64]
    spacing: float
    rms: float


def _grid_intervals(x: NDArray[np.float64]) -> int:
    """Intervals of the uniform grid: the span over the median spacing, rounded."""
    median = float(np.median(np.diff(x)))
    return max(round(float(x[-1] - x[0]) / median), 1)


def _extended(x: NDArray[np.float64], z: NDArray[np.float64], u: NDArray[np.float64]) -> NDArray:
    """z at positions ``u``, continued beyond each end by its point reflection (the slope
    mirrored: no kink at the ends)."""
    lo, hi = float(x[0]), float(x[-1])
    below, above = u < lo, u > hi
    out = np.interp(np.where(below, 2 * lo - u, np.where(above, 2 * hi - u, u)), x, z)
    out[below] = 2 * z[0] - out[below]
    out[above] = 2 * z[-1] - out[above]
    return out


def slope_spectrum(x: NDArray[np.float64], z: NDArray[np.float64]) -> SlopeSpectrum | None:
    """The Welch spectrum of the slope of ``z`` over ``x`` on a uniform grid of the median
    spacing, or None where the grid would exceed :data:`MAX_GRID_FACTOR` times the samples.

    Parameters
    ----------
    x : ndarray
        Strictly increasing positions [m] or times [s], at least 2.
    z : ndarray
        Elevations [m].
    """
    n = _grid_intervals(x)
    if n < 2 or n + 1 > MAX_GRID_FACTOR * x.size:
        return None
    d = float(x[-1] - x[0]) / n
    mean = float(z[-1] - z[0]) / (n * d)
    length = min(SEGMENT_SAMPLES, 1 << int(math.log2(n)))
    half = length // 2
    window = np.hanning(length + 2)[1:-1]
    power = np.zeros(length // 2 + 1)
    squares, count = 0.0, 0
    for start in range(-half, n, half):
        u = x[0] + d * np.arange(start, start + length + 1)
        s = np.diff(_extended(x, z, u)) / d - mean
        squares += float(np.dot(s, s))
        count += s.size
        power += np.abs(np.fft.rfft(s * window)) ** 2
    frequency = np.asarray(np.fft.rfftfreq(length, d), dtype=np.float64)
    return SlopeSpectrum(frequency, power, d, math.sqrt(squares / count))


def share_frequency(spectrum: SlopeSpectrum, share: float = CONTENT_SHARE) -> float:
    """The frequency n* [cycles/m] or [Hz] below which ``share`` of the slope power lies
    (linear within its bin: bin k spans f_k ± half a bin width, from 0 to the grid's Nyquist
    frequency)."""
    f, p = spectrum.frequency, spectrum.power
    nyquist = 0.5 / spectrum.spacing
    cumulative = np.cumsum(p) / float(np.sum(p))
    k = min(int(np.searchsorted(cumulative, share)), f.size - 1)
    half = 0.5 * float(f[1] - f[0]) if f.size > 1 else nyquist
    lower, upper = max(float(f[k]) - half, 0.0), min(float(f[k]) + half, nyquist)
    below = float(cumulative[k - 1]) if k > 0 else 0.0
    within = (share - below) / max(float(cumulative[k]) - below, 1e-300)
    return lower + (upper - lower) * min(max(within, 0.0), 1.0)


def content_finest_feature(
    axis: Literal["distance", "time"],
    x: NDArray[np.float64],
    z: NDArray[np.float64],
    name: str,
) -> RoadFeature | None:
    """The finest feature of a loaded profile, from its content (see the module docstring).

    Parameters
    ----------
    axis : {"distance", "time"}
        Whether ``x`` is distance [m] or time [s].
    x, z : ndarray
        The profile's samples (strictly increasing ``x``, finite values) [m] or [s], [m].
    name : str
        The profile's label, for messages.

    Returns
    -------
    RoadFeature or None
        The shortest wavelength [m] (period [s]) carrying :data:`CONTENT_SHARE` of the slope
        (elevation-rate) variance; twice the median spacing for a profile too irregular to
        resample; None for a profile without slope content.
    """
    length = "wavelength" if axis == "distance" else "period"
    rate = "slope" if axis == "distance" else "elevation-rate"
    if x.size < 3:
        return None  # a straight line
    spectrum = slope_spectrum(x, z)
    if spectrum is None:
        spacing = 2.0 * float(np.median(np.diff(x)))
        unit = "spacing" if axis == "distance" else "time spacing"
        what = f"twice the median sample {unit} of {name!r} (too irregular for a spectrum)"
        return RoadFeature(spacing, axis, what)
    scale = float(np.max(np.abs(z)))
    if spectrum.rms <= max(_SLOPE_FLOOR, _ROUNDING * scale / spectrum.spacing):
        return None
    size = 1.0 / share_frequency(spectrum)
    what = (
        f"the finest {length} of {name!r} (the shortest still carrying "
        f"{100 * CONTENT_SHARE:g} % of its {rate} variance)"
    )
    return RoadFeature(size, axis, what)
