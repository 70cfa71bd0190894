"""Geometry of the 3D view, computed from a run without touching the scene: the state at an
instant (:func:`frame_at`), spring tubes (:func:`helix_points`, :func:`helix_tube`), the road
meshes (:func:`road_geometry`) and the motor's colour (:func:`current_color`).

Units: metres, z up, x along the road.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from app.dashboard.compute.pipeline import ControllerRun

__all__ = [
    "Frame",
    "Mesh",
    "frame_at",
    "helix_points",
    "helix_tube",
    "zigzag_ribbon",
    "current_color",
    "road_geometry",
    "ROAD_HALF_WIDTH",
    "PINNED_ROAD_HALF_WIDTH",
    "LEAD_M",
]

ROAD_HALF_WIDTH = 0.45
LEAD_M = 15.0  # flat road before and after the profile [m]
PINNED_ROAD_HALF_WIDTH = 0.15  # the pinned car's lane, just wider than its tyre [m]


@dataclass(frozen=True)
class Frame:
    """State of the animation at one instant (SI; displacements not yet exaggerated)."""

    time_s: float
    distance_m: float
    zg_m: float
    zs_m: float
    zemd_m: float
    zu_m: float
    current_a: float
    power_w: float
    capacitor_v: float


def frame_at(run: ControllerRun, speed_m_s: float, time_s: float) -> Frame:
    """Linearly interpolated state of ``run`` at ``time_s`` [s] (clipped to the record)."""
    t = run.series.time_s
    ts = min(max(float(time_s), float(t[0])), float(t[-1]))
    k = min(int(np.searchsorted(t, ts, side="right")) - 1, t.size - 2)
    k = max(k, 0)
    w = (ts - t[k]) / (t[k + 1] - t[k]) if t.size > 1 else 0.0

    def at(a: NDArray[np.float64]) -> float:
        return float(a[k] + w * (a[k + 1] - a[k])) if a.size > 1 else float(a[0])

    return Frame(
        time_s=ts,
        distance_m=speed_m_s * ts,
        zg_m=at(run.series.zg_m),
        zs_m=at(run.series.zs_m),
        zemd_m=at(run.series.zemd_m),
        zu_m=at(run.series.zu_m),
        current_a=at(run.series.current_a),
        power_w=at(run.power_w),
        capacitor_v=at(run.series.capacitor_v),
    )


def helix_points(
    coils: int = 7, radius: float = 0.05, points_per_coil: int = 14, direction: float = 1.0
) -> NDArray[np.float64]:
    """Centre line of a unit-length helix along z (0 → ``direction``), shape (N, 3).

    Scaled along z by the spring's length, its coils stretch and compress. Short straight
    ends stand for the spring seats.
    """
    n = coils * points_per_coil
    s = np.linspace(0.0, 1.0, n + 1)
    angle = 2.0 * np.pi * coils * s
    z = 0.06 + 0.88 * s
    pts = np.stack([radius * np.cos(angle), radius * np.sin(angle), z], axis=1)
    pts = np.vstack([[radius, 0.0, 0.0], pts, [pts[-1, 0], pts[-1, 1], 1.0]])
    pts[:, 2] *= direction
    return pts


def helix_tube(
    centre: NDArray[np.float64], wire_radius: float, rest_length: float, sides: int = 6
) -> tuple[NDArray[np.float32], NDArray[np.uint32]]:
    """A tube of ``wire_radius`` [m] around a unit-length helix (vertices, faces).

    The mesh is drawn with a z scale equal to the spring's length; the wire's vertical
    extent is divided by ``rest_length`` [m] so that the wire is round at rest. A mesh, not
    fat line segments: those cost ~15 ms per frame in software WebGL.
    """
    tangent = np.gradient(centre, axis=0)
    tangent[:, 2] *= rest_length  # the tube is round in the scaled (shown) coordinates
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    radial = centre * np.array([1.0, 1.0, 0.0])
    radial /= np.linalg.norm(radial, axis=1, keepdims=True)
    normal = np.cross(tangent, radial)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    radial = np.cross(normal, tangent)
    phi = 2.0 * np.pi * np.arange(sides) / sides
    offsets = wire_radius * (
        np.cos(phi)[None, :, None] * radial[:, None, :]
        + np.sin(phi)[None, :, None] * normal[:, None, :]
    )
    offsets[..., 2] /= rest_length
    verts = (centre[:, None, :] + offsets).reshape(-1, 3).astype(np.float32)
    ring = np.arange(centre.shape[0] - 1, dtype=np.uint32)[:, None] * sides
    j = np.arange(sides, dtype=np.uint32)[None, :]
    a, b = ring + j, ring + (j + 1) % sides
    c, d = a + sides, b + sides
    faces = np.concatenate([np.stack([a, b, c], -1), np.stack([b, d, c], -1)]).reshape(-1, 3)
    return verts, faces.astype(np.uint32)


def zigzag_ribbon(
    coils: int = 5, radius: float = 0.05, width: float = 0.012, direction: float = 1.0
) -> Mesh:
    """A flat zigzag spring of unit length along z (0 → ``direction``), in the x–z plane.

    The light spring of the pinned car: a band ``width`` [m] wide along a zigzag of
    ``2 * coils`` strokes between x = ±``radius`` [m], with straight ends like
    :func:`helix_points`, its triangles given in both windings so it shows from either side.
    About 50 triangles against ~1000 of a :func:`helix_tube`: software WebGL pays for every
    triangle in every frame. Offsets are horizontal, so the band keeps its width whatever the
    z scale (the spring's length) it is drawn with.
    """
    n = 2 * coils
    z = np.concatenate([[0.0], 0.06 + 0.88 * np.arange(n + 1) / n, [1.0]])
    k = np.arange(n + 1)
    zig = np.where(k % 2 == 1, radius, -radius)
    zig[0] = zig[-1] = 0.0  # the first and last strokes start and end on the axis
    x = np.concatenate([[0.0], zig, [0.0]])
    z *= direction
    lower = np.stack([x - width / 2, np.zeros_like(x), z], axis=1).astype(np.float32)
    upper = np.stack([x + width / 2, np.zeros_like(x), z], axis=1).astype(np.float32)
    verts, faces = _strip(lower, upper)
    # Both faces in the mesh: a translucent material drawn double-sided costs two passes.
    return verts, np.concatenate([faces, faces[:, ::-1]])


def current_color(current_a: float, scale_a: float) -> tuple[int, int, int]:
    """Colour of the EMD housing: grey-blue at no current → yellow → red at ``scale_a``."""
    x = min(abs(current_a) / max(scale_a, 1e-9), 1.0)
    stops = ((0.0, (90, 110, 150)), (0.5, (240, 200, 40)), (1.0, (230, 40, 30)))
    for (x0, c0), (x1, c1) in itertools.pairwise(stops):
        if x <= x1:
            u = (x - x0) / (x1 - x0)
            r, g, b = (round(lo + u * (hi - lo)) for lo, hi in zip(c0, c1, strict=True))
            return r, g, b
    return stops[-1][1]


Mesh = tuple[NDArray[np.float32], NDArray[np.uint32]]


def _strip(lower: NDArray[np.float32], upper: NDArray[np.float32]) -> Mesh:
    """Triangle strip between two polylines of equal length (vertices, faces)."""
    n = lower.shape[0]
    verts = np.empty((2 * n, 3), dtype=np.float32)
    verts[0::2] = lower
    verts[1::2] = upper
    i = np.arange(n - 1, dtype=np.uint32) * 2
    faces = np.concatenate(
        [np.stack([i, i + 2, i + 1], axis=1), np.stack([i + 1, i + 2, i + 3], axis=1)]
    ).astype(np.uint32)
    return verts, faces


def road_geometry(
    run: ControllerRun, speed_m_s: float, half_width_m: float = ROAD_HALF_WIDTH
) -> tuple[Mesh, Mesh, Mesh]:
    """Road surface ``2 * half_width_m`` [m] wide, its near side wall (the profile's
    silhouette) and lane stripes every 2 m.

    Plain triangle meshes only: fat line segments along a 200 m profile cost ~50 ms per frame
    in software WebGL, these cost next to nothing.
    """
    x = speed_m_s * run.series.time_s
    z = run.series.zg_m
    x_end = float(x[-1])
    lead_in = np.linspace(-LEAD_M, 0.0, 16)[:-1]
    lead_out = np.linspace(x_end, x_end + LEAD_M, 16)[1:]
    xs = np.concatenate([lead_in, x, lead_out])
    zs = np.concatenate([np.full(lead_in.size, z[0]), z, np.full(lead_out.size, z[-1])])
    n = xs.size

    def line(y: float, height: NDArray[np.float64]) -> NDArray[np.float32]:
        return np.stack([xs, np.full(n, y), height], axis=1).astype(np.float32)

    surface = _strip(line(-half_width_m, zs), line(half_width_m, zs))
    bottom = np.full(n, float(zs.min()) - 0.004)
    wall = _strip(line(-half_width_m, bottom), line(-half_width_m, zs))
    x0 = np.arange(math.ceil(xs[0] / 2.0) * 2.0, xs[-1] - 0.2, 2.0)
    quads = []
    for dx in (0.0, 0.12):
        zq = np.interp(x0 + dx, xs, zs) + 0.0008
        for y in (-0.95 * half_width_m, 0.95 * half_width_m):
            quads.append(np.stack([x0 + dx, np.full(x0.size, y), zq], axis=1))
    # per stripe: 4 corners (x0,-y) (x0,+y) (x1,-y) (x1,+y)
    corners = np.stack([quads[0], quads[1], quads[2], quads[3]], axis=1).reshape(-1, 3)
    j = np.arange(x0.size, dtype=np.uint32)[:, None] * 4
    stripe_faces = np.concatenate([j + np.array([0, 2, 1]), j + np.array([1, 2, 3])])
    stripe_faces = stripe_faces.astype(np.uint32)
    stripes = (corners.astype(np.float32), stripe_faces)
    return surface, wall, stripes
