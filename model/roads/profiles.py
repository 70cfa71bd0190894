"""Road profiles for the time domain (docs/model.md §3): the sampled road and CSV import.

The paper's measured Tehran road (its Fig. 12) is not published; its stand-ins are a
:class:`RoadProfile` synthesised from the ISO 8608 spectrum (:mod:`model.roads.synthesis`), an
event road (:mod:`model.roads.events`), or one loaded by :func:`load_profile_csv` from a file
with header ``distance_m,elevation_m`` or ``time_s,elevation_m``.

The finest feature of a loaded profile (:attr:`RoadProfile.content_feature`, for the resolution
rule of docs/model.md §3.4) follows from its content, not its sample spacing: the shortest
wavelength (period) that still carries 99 % of its slope (elevation-rate) variance, from its
spectrum (:mod:`model.roads.content`). A profiler samples every millimetre, an accelerometer
at 20 kHz, far finer than the road's content: such a profile runs at the law's default step
unless its content itself is fine.
"""

from __future__ import annotations

import hashlib
import io
import os
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from model.limits import RoadFeature
from model.roads.content import content_finest_feature

__all__ = [
    "RoadProfile",
    "RoadProfileError",
    "load_profile_csv",
    "MAX_CSV_BYTES",
    "MAX_CSV_ROWS",
    "MAX_ABS_ELEVATION_M",
    "MAX_ABS_POSITION",
    "MAX_SLOPE",
    "MAX_VERTICAL_SPEED_M_S",
    "check_plausible",
]


MAX_CSV_BYTES = 20 * 1024 * 1024
MAX_CSV_ROWS = 1_000_000
_MIN_CSV_ROWS = 2

MAX_ABS_ELEVATION_M = 1e4
"""Largest |elevation| of an imported profile [m]: absolute altitude is allowed (a measured
profile may carry it), 10 km is beyond any road."""
MAX_ABS_POSITION = 1e7
"""Largest |distance| [m] or |time| [s] of an imported sample (10 000 km, 116 days)."""
MAX_SLOPE = 1.0
"""Steepest |Δz/Δx| between neighbouring samples of a distance profile (1:1, 45°)."""
MAX_VERTICAL_SPEED_M_S = 50.0
"""Fastest |Δz/Δt| between neighbouring samples of a time profile [m/s]: a 1:1 slope passed at
180 km/h."""


class RoadProfileError(ValueError):
    """A road profile that cannot be used (malformed file, bad values, too short, …)."""


@dataclass(frozen=True)
class RoadProfile:
    """Road elevation along distance or time, linearly interpolated between samples.

    Attributes
    ----------
    axis : {"distance", "time"}
        Whether ``x`` is distance along the road [m] or time [s].
    x : ndarray
        Strictly increasing sample positions [m] or times [s].
    elevation_m : ndarray
        Road elevation z_g at ``x`` [m].
    name : str
        Label for display.
    """

    axis: Literal["distance", "time"]
    x: NDArray[np.float64]
    elevation_m: NDArray[np.float64]
    name: str = "profile"

    def __post_init__(self) -> None:
        if self.axis not in ("distance", "time"):
            raise RoadProfileError(f"axis must be 'distance' or 'time', got {self.axis!r}")
        x = np.asarray(self.x, dtype=float)
        z = np.asarray(self.elevation_m, dtype=float)
        if x.ndim != 1 or x.shape != z.shape or x.size < _MIN_CSV_ROWS:
            raise RoadProfileError("a road profile needs ≥ 2 samples of x and elevation")
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(z))):
            raise RoadProfileError("road profile values must be finite")
        with np.errstate(over="ignore"):  # a step beyond the float range still increases
            increasing = bool(np.all(np.diff(x) > 0))
        if not increasing:
            raise RoadProfileError(f"{self.axis} must be strictly increasing")
        x.setflags(write=False)
        z.setflags(write=False)
        object.__setattr__(self, "x", x)
        object.__setattr__(self, "elevation_m", z)

    @cached_property
    def digest(self) -> str:
        """Content key of the profile (axis and every sample): equal profiles, equal digests."""
        h = hashlib.blake2b(self.axis.encode(), digest_size=16)
        h.update(self.x.tobytes())
        h.update(self.elevation_m.tobytes())
        return h.hexdigest()

    @cached_property
    def content_feature(self) -> RoadFeature | None:
        """The finest feature of the profile's content (:mod:`model.roads.content`): the
        shortest wavelength [m] (period [s]) still carrying 99 % of its slope variance; None
        where it has no slope content (constant, a constant grade). Computed once."""
        return content_finest_feature(self.axis, self.x, self.elevation_m, self.name)

    def max_duration_s(self, speed_m_s: float) -> float:
        """Longest time the profile covers at ``speed_m_s`` [m/s], starting at its first sample."""
        span = float(self.x[-1] - self.x[0])
        return span if self.axis == "time" else span / speed_m_s

    def elevation_at(self, time_s: ArrayLike, speed_m_s: float) -> NDArray[np.float64]:
        """Elevation z_g [m] met by the tyre at times ``time_s`` [s] from the profile's start.

        Distance profiles are passed at constant speed: position = x[0] + v·t.
        """
        t = np.asarray(time_s, dtype=float)
        pos = self.x[0] + (t if self.axis == "time" else speed_m_s * t)
        return np.interp(pos, self.x, self.elevation_m)


def check_plausible(
    axis: Literal["distance", "time"],
    x: NDArray[np.float64],
    elevation_m: NDArray[np.float64],
    where: Callable[[int], str],
) -> None:
    """Reject values no real road has: the bounds above (sizes that would overflow the model).

    Parameters
    ----------
    axis : {"distance", "time"}
    x, elevation_m : ndarray
        Finite samples (slopes are judged where ``x`` increases).
    where : callable
        ``where(k)`` names sample ``k`` in the message (e.g. ``"line 5"``).

    Raises
    ------
    RoadProfileError
        Naming the first offending sample and the allowed bound.
    """
    bad = np.flatnonzero(np.abs(x) > MAX_ABS_POSITION)
    if bad.size:
        unit = "m" if axis == "distance" else "s"
        raise RoadProfileError(
            f"{where(int(bad[0]))}: {axis} {x[bad[0]]:g} {unit} is implausible: allowed "
            f"|{axis}| ≤ {MAX_ABS_POSITION:g} {unit}"
        )
    bad = np.flatnonzero(np.abs(elevation_m) > MAX_ABS_ELEVATION_M)
    if bad.size:
        raise RoadProfileError(
            f"{where(int(bad[0]))}: elevation {elevation_m[bad[0]]:g} m is implausible: "
            f"allowed |elevation| ≤ {MAX_ABS_ELEVATION_M:g} m"
        )
    limit = MAX_SLOPE if axis == "distance" else MAX_VERTICAL_SPEED_M_S
    dx = np.diff(x)
    with np.errstate(divide="ignore", invalid="ignore"):  # dx ≤ 0 is reported elsewhere
        rate = np.where(dx > 0, np.abs(np.diff(elevation_m)) / dx, 0.0)
    bad = np.flatnonzero(rate > limit)
    if bad.size:
        k = int(bad[0])
        what = (
            f"a slope of {rate[k]:.3g}, steeper than 1:1"
            if axis == "distance"
            else f"a vertical road speed of {rate[k]:.3g} m/s, over {limit:g} m/s"
        )
        raise RoadProfileError(
            f"{where(k + 1)}: {what} from the sample before is implausible for a road"
        )


def _read_text(source: str | os.PathLike[str] | bytes, name: str | None) -> tuple[str, str]:
    """(text, label) of a CSV path or content, refusing huge or non-UTF-8 files."""
    if isinstance(source, bytes):
        data, label = source, name or "uploaded CSV"
    else:
        path = os.fspath(source)
        label = name or os.path.basename(path)
        try:
            size = os.path.getsize(path)
        except OSError as exc:
            raise RoadProfileError(f"cannot read {path!r}: {exc.strerror}") from None
        if size > MAX_CSV_BYTES:
            raise RoadProfileError(
                f"{label}: file is {size / 2**20:.1f} MiB; allowed ≤ {MAX_CSV_BYTES // 2**20} MiB"
            )
        with open(path, "rb") as fh:
            data = fh.read()
    if len(data) > MAX_CSV_BYTES:
        raise RoadProfileError(
            f"{label}: file is {len(data) / 2**20:.1f} MiB; allowed ≤ {MAX_CSV_BYTES // 2**20} MiB"
        )
    try:
        return data.decode("utf-8-sig"), label
    except UnicodeDecodeError:
        raise RoadProfileError(f"{label}: not a UTF-8 text file") from None


def _parse_rows(rows: list[str], label: str) -> NDArray[np.float64]:
    """The data rows as an (n, 2) array of finite numbers; errors name the line."""
    values = np.empty((len(rows), 2))
    for k, row in enumerate(rows):
        cells = row.split(",")
        if len(cells) != 2:
            raise RoadProfileError(f"{label}, line {k + 2}: expected 2 values, got {len(cells)}")
        try:
            values[k] = [float(c) for c in cells]
        except ValueError:
            raise RoadProfileError(f"{label}, line {k + 2}: {row!r} is not numeric") from None
        if not np.all(np.isfinite(values[k])):
            raise RoadProfileError(f"{label}, line {k + 2}: {row!r} is not finite")
    return values


def _header_line(text: str) -> tuple[int, str | None]:
    """(lines up to and including the first non-blank one, that line stripped), or (0, None)."""
    for k, line in enumerate(io.StringIO(text)):
        if line.strip():
            return k + 1, line.strip()
    return 0, None


def _fast_rows(text: str, skip: int) -> NDArray[np.float64] | None:
    """The data rows after ``skip`` lines as an (n, 2) array of finite numbers, read by numpy's
    C reader (a 200 001-row file in ~0.1 s, no Python object per cell); None where it cannot
    read them all as such (then :func:`_parse_rows` reads them and names the line)."""
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # "input contained no data": counted below
            values = np.loadtxt(
                io.StringIO(text), delimiter=",", skiprows=skip, comments=None, ndmin=2
            )
    except ValueError:
        return None
    if values.shape[1:] != (2,) or not np.all(np.isfinite(values)):
        return None
    return np.asarray(values, dtype=np.float64)


def _check_row_count(rows: int, label: str) -> None:
    if rows > MAX_CSV_ROWS:
        raise RoadProfileError(f"{label}: {rows} rows; allowed ≤ {MAX_CSV_ROWS}")
    if rows < _MIN_CSV_ROWS:
        raise RoadProfileError(f"{label}: needs at least {_MIN_CSV_ROWS} data rows")


def load_profile_csv(
    source: str | os.PathLike[str] | bytes, name: str | None = None
) -> RoadProfile:
    """Read a road profile CSV: header ``distance_m,elevation_m`` or ``time_s,elevation_m``.

    Parameters
    ----------
    source : path or bytes
        A file path, or the file's content as bytes (e.g. an upload).
    name : str, optional
        Label; default the file name.

    Raises
    ------
    RoadProfileError
        Empty or huge file, missing or unknown columns, non-numeric or non-finite values,
        non-increasing time or distance, fewer than 2 rows. The message says which row.
    """
    text, label = _read_text(source, name)
    skip, first = _header_line(text)
    if first is None:
        raise RoadProfileError(f"{label}: the file is empty")
    header = [h.strip().lower() for h in first.split(",")]
    allowed = "'distance_m,elevation_m' or 'time_s,elevation_m'"
    if len(header) != 2 or header[1] != "elevation_m" or header[0] not in ("distance_m", "time_s"):
        raise RoadProfileError(f"{label}: header is {first!r}; expected {allowed}")
    values = _fast_rows(text, skip)
    if values is None:  # numpy's reader refused a row: read them one by one to name it
        rows = [ln.strip() for ln in io.StringIO(text) if ln.strip()][1:]
        _check_row_count(len(rows), label)
        values = _parse_rows(rows, label)
    _check_row_count(values.shape[0], label)
    axis: Literal["distance", "time"] = "distance" if header[0] == "distance_m" else "time"
    check_plausible(axis, values[:, 0], values[:, 1], lambda k: f"{label}, line {k + 2}")
    steps = np.diff(values[:, 0])
    if np.any(steps <= 0):
        bad = int(np.argmax(steps <= 0)) + 3
        raise RoadProfileError(f"{label}, line {bad}: {header[0]} must be strictly increasing")
    return RoadProfile(axis=axis, x=values[:, 0], elevation_m=values[:, 1], name=label)
