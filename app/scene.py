"""The 3D quarter car of one browser tab, animated from the time simulation.

Layout (z up, metres, side view along −y): the road surface moves under the tyre at the
vehicle's speed; the wheel (unsprung mass m_u) sits on the tyre spring k_t; the suspension
spring k_s joins wheel and body; beside it the EMD: the series spring k_a, the EMD mass m_EMD
carrying the motor housing, and the rod hanging from the sprung body m_s. Displacements from the
simulation are multiplied by the *exaggeration* so millimetres are visible. The housing's colour
and a lamp show the coil current and the power into the circuit.

Per frame only ~9 small property updates are sent (positions of four frames, scales of three
springs, a colour and a scale), in one ``client.atomic()`` batch.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from app.compute import ControllerRun

__all__ = ["Frame", "QuarterCarScene", "frame_at", "helix_points", "helix_tube", "current_color"]

WHEEL_RADIUS = 0.30
HUB_Z = WHEEL_RADIUS  # static hub height above the road [m]
EMD_Z = 0.62  # static centre of the EMD mass
BODY_Z = 1.10  # static centre of the sprung body
BODY_HALF_H = 0.14
HUB_TOP = 0.08  # spring seats above the hub
EMD_HALF_H = 0.05
EMD_X = 0.20  # EMD column (+x), suspension spring at −x
SPRING_X = -0.20
ROAD_HALF_WIDTH = 0.45
# Cheap in software WebGL (SwiftShader): shadows would cost a shadow-map pass per frame, and
# the toon material is lighter per pixel than the default physically based one.
_CHEAP_SURFACE = {"cast_shadow": False, "receive_shadow": False, "material": "toon5"}
LEAD_M = 15.0  # flat road before and after the profile [m]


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
    t = run.time_s
    ts = min(max(float(time_s), float(t[0])), float(t[-1]))
    k = min(int(np.searchsorted(t, ts, side="right")) - 1, t.size - 2)
    k = max(k, 0)
    w = (ts - t[k]) / (t[k + 1] - t[k]) if t.size > 1 else 0.0

    def at(a: NDArray[np.float64]) -> float:
        return float(a[k] + w * (a[k + 1] - a[k])) if a.size > 1 else float(a[0])

    return Frame(
        time_s=ts,
        distance_m=speed_m_s * ts,
        zg_m=at(run.zg_m),
        zs_m=at(run.zs_m),
        zemd_m=at(run.zemd_m),
        zu_m=at(run.zu_m),
        current_a=at(run.current_a),
        power_w=at(run.power_w),
        capacitor_v=at(run.capacitor_v),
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


def _road_geometry(run: ControllerRun, speed_m_s: float) -> tuple[Mesh, Mesh, Mesh]:
    """Road surface, its near side wall (the profile's silhouette) and lane stripes every 2 m.

    Plain triangle meshes only: fat line segments along a 200 m profile cost ~50 ms per frame
    in software WebGL, these cost next to nothing.
    """
    x = speed_m_s * run.time_s
    z = run.zg_m
    x_end = float(x[-1])
    lead_in = np.linspace(-LEAD_M, 0.0, 16)[:-1]
    lead_out = np.linspace(x_end, x_end + LEAD_M, 16)[1:]
    xs = np.concatenate([lead_in, x, lead_out])
    zs = np.concatenate([np.full(lead_in.size, z[0]), z, np.full(lead_out.size, z[-1])])
    n = xs.size

    def line(y: float, height: NDArray[np.float64]) -> NDArray[np.float32]:
        return np.stack([xs, np.full(n, y), height], axis=1).astype(np.float32)

    surface = _strip(line(-ROAD_HALF_WIDTH, zs), line(ROAD_HALF_WIDTH, zs))
    bottom = np.full(n, float(zs.min()) - 0.004)
    wall = _strip(line(-ROAD_HALF_WIDTH, bottom), line(-ROAD_HALF_WIDTH, zs))
    x0 = np.arange(math.ceil(xs[0] / 2.0) * 2.0, xs[-1] - 0.2, 2.0)
    quads = []
    for dx in (0.0, 0.12):
        zq = np.interp(x0 + dx, xs, zs) + 0.0008
        for y in (-0.95 * ROAD_HALF_WIDTH, 0.95 * ROAD_HALF_WIDTH):
            quads.append(np.stack([x0 + dx, np.full(x0.size, y), zq], axis=1))
    # per stripe: 4 corners (x0,-y) (x0,+y) (x1,-y) (x1,+y)
    corners = np.stack([quads[0], quads[1], quads[2], quads[3]], axis=1).reshape(-1, 3)
    j = np.arange(x0.size, dtype=np.uint32)[:, None] * 4
    stripe_faces = np.concatenate([j + np.array([0, 2, 1]), j + np.array([1, 2, 3])])
    stripe_faces = stripe_faces.astype(np.uint32)
    stripes = (corners.astype(np.float32), stripe_faces)
    return surface, wall, stripes


class QuarterCarScene:
    """Scene nodes of one client's quarter car, and their per-frame update.

    Parameters
    ----------
    scene : viser.SceneApi
        The client's own scene (``client.scene``).
    """

    def __init__(self, scene: Any) -> None:
        self._scene = scene
        self._exaggeration = 1.0
        self._current_scale_a = 1.0
        self._power_scale_w = 1.0
        self._road_nodes: list = []
        self._road_key: object = None
        s = scene
        # Cheap lighting: the default image-based environment map costs ~25 ms per frame in
        # software WebGL; a hemisphere light plus the default lights look nearly the same.
        s.configure_environment_map(None)
        s.configure_default_lights(enabled=False, cast_shadow=False)
        s.add_light_hemisphere(
            "/hemisphere", sky_color=(255, 255, 255), ground_color=(120, 120, 130), intensity=1.6
        )
        s.add_light_directional("/sun", intensity=2.0, position=(1.5, -3.0, 4.0))
        self.road = s.add_frame("/car/road", show_axes=False)
        self.wheel = s.add_frame("/car/wheel", show_axes=False, position=(0.0, 0.0, HUB_Z))
        q_wheel = (math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0)  # axis along y
        s.add_cylinder(
            "/car/wheel/tyre",
            radius=WHEEL_RADIUS,
            height=0.20,
            color=(45, 45, 50),
            opacity=0.45,
            wxyz=q_wheel,
            radial_segments=40,
            **_CHEAP_SURFACE,
        )
        s.add_cylinder(
            "/car/wheel/rim",
            radius=0.15,
            height=0.21,
            color=(170, 170, 180),
            wxyz=q_wheel,
            **_CHEAP_SURFACE,
        )
        s.add_box(
            "/car/wheel/hub_mass",
            color=(230, 120, 30),
            dimensions=(0.62, 0.16, 0.10),
            position=(0.0, 0.0, HUB_TOP - 0.05),
            **_CHEAP_SURFACE,
        )
        seat = (SPRING_X, 0.0, HUB_TOP)
        self.tyre_spring = self._spring(
            "/car/wheel/tyre_spring", helix_points(coils=5, radius=0.045, direction=-1.0),
            color=(200, 90, 20), position=(0.0, -0.16, 0.0), rest_length=HUB_Z,
        )  # fmt: skip
        self.ks_spring = self._spring(
            "/car/wheel/ks_spring", helix_points(coils=7, radius=0.07), color=(40, 150, 60),
            position=seat, rest_length=BODY_Z - BODY_HALF_H - HUB_Z - HUB_TOP,
        )  # fmt: skip
        self.ka_spring = self._spring(
            "/car/wheel/ka_spring", helix_points(coils=5, radius=0.045), color=(130, 60, 170),
            position=(EMD_X, 0.0, HUB_TOP), rest_length=EMD_Z - EMD_HALF_H - HUB_Z - HUB_TOP,
        )  # fmt: skip
        self.emd = s.add_frame("/car/emd", show_axes=False, position=(EMD_X, 0.0, EMD_Z))
        s.add_box(
            "/car/emd/mass",
            color=(120, 80, 160),
            dimensions=(0.14, 0.14, 2 * EMD_HALF_H),
            **_CHEAP_SURFACE,
        )
        self.housing = s.add_cylinder(
            "/car/emd/housing",
            radius=0.05,
            height=0.24,
            color=current_color(0.0, 1.0),
            position=(0.0, 0.0, EMD_HALF_H + 0.12),
            **_CHEAP_SURFACE,
        )
        self.lamp = s.add_icosphere(
            "/car/emd/lamp",
            radius=0.035,
            color=(255, 190, 0),
            position=(0.0, -0.09, EMD_HALF_H + 0.12),
            scale=0.2,
            **_CHEAP_SURFACE,
        )
        self.body = s.add_frame("/car/body", show_axes=False, position=(0.0, 0.0, BODY_Z))
        s.add_box(
            "/car/body/shell",
            color=(70, 120, 180),
            dimensions=(1.0, 0.6, 2 * BODY_HALF_H),
            **_CHEAP_SURFACE,
        )
        s.add_cylinder(
            "/car/body/rod",
            radius=0.016,
            height=0.34,
            color=(200, 200, 210),
            position=(EMD_X, 0.0, -BODY_HALF_H - 0.17),
            **_CHEAP_SURFACE,
        )
        for name, text, pos in (
            ("/car/body/label", "sprung mass m_s", (-0.5, -0.32, BODY_HALF_H)),
            ("/car/emd/label", "EMD: mass m_EMD + motor", (0.09, -0.08, 0.0)),
            ("/car/wheel/label", "wheel m_u", (-0.32, -0.1, 0.0)),
            ("/car/wheel/ks_label", "k_s", (SPRING_X - 0.09, -0.08, 0.35)),
            ("/car/wheel/ka_label", "k_a", (EMD_X + 0.06, -0.05, 0.14)),
            ("/car/wheel/kt_label", "k_t (tyre)", (0.06, -0.18, -0.2)),
        ):
            s.add_label(name, text, position=pos, font_screen_scale=0.8)
        self.readout = s.add_label(
            "/car/emd/readout", "i = 0 A", position=(0.09, -0.08, 0.3), font_screen_scale=0.8
        )

    def _spring(
        self,
        name: str,
        centre: NDArray[np.float64],
        color: tuple[int, int, int],
        position: tuple[float, float, float],
        rest_length: float,
    ) -> Any:
        verts, faces = helix_tube(centre, wire_radius=0.006, rest_length=rest_length)
        return self._scene.add_mesh_simple(
            name, verts, faces, color=color, position=position,
            scale=(1.0, 1.0, rest_length), **_CHEAP_SURFACE,
        )  # fmt: skip

    @property
    def exaggeration(self) -> float:
        """Factor applied to every displacement in the view [-]."""
        return self._exaggeration

    def set_run(
        self, run: ControllerRun, speed_m_s: float, exaggeration: float, road_key: object
    ) -> None:
        """Show a new run: rebuild the road if it changed, set the colour scales."""
        self._current_scale_a = max(float(np.max(np.abs(run.current_a))), 1e-6)
        self._power_scale_w = max(float(np.max(np.abs(run.power_w))), 1e-6)
        if road_key != self._road_key:
            for node in self._road_nodes:
                node.remove()
            surface, wall, stripes = _road_geometry(run, speed_m_s)
            k = float(exaggeration)
            s = self._scene
            self._road_nodes = [
                s.add_mesh_simple(
                    f"/car/road/{name}",
                    verts,
                    faces,
                    color=color,
                    side="double",
                    scale=(1.0, 1.0, k),
                    **_CHEAP_SURFACE,
                )
                for name, (verts, faces), color in (
                    ("surface", surface, (120, 120, 125)),
                    ("wall", wall, (70, 70, 75)),
                    ("stripes", stripes, (250, 250, 250)),
                )
            ]
            self._road_key = road_key
        self._exaggeration = float(exaggeration)
        self._set_road_scale()

    def set_exaggeration(self, exaggeration: float) -> None:
        """Change the motion exaggeration (road relief included)."""
        self._exaggeration = float(exaggeration)
        self._set_road_scale()

    def _set_road_scale(self) -> None:
        for node in self._road_nodes:
            node.scale = (1.0, 1.0, self._exaggeration)

    def show(self, frame: Frame, readout: bool = False) -> None:
        """Move the nodes to ``frame`` (call inside ``client.atomic()``)."""
        k = self._exaggeration
        zg, zu, ze, zs = (k * frame.zg_m, k * frame.zu_m, k * frame.zemd_m, k * frame.zs_m)
        hub = HUB_Z + zu
        emd = EMD_Z + ze
        body = BODY_Z + zs
        self.road.position = (-frame.distance_m, 0.0, 0.0)
        self.wheel.position = (0.0, 0.0, hub)
        self.emd.position = (EMD_X, 0.0, emd)
        self.body.position = (0.0, 0.0, body)
        self.tyre_spring.scale = (1.0, 1.0, max(hub - zg, 0.02))
        self.ks_spring.scale = (1.0, 1.0, max(body - BODY_HALF_H - hub - HUB_TOP, 0.02))
        self.ka_spring.scale = (1.0, 1.0, max(emd - EMD_HALF_H - hub - HUB_TOP, 0.02))
        self.housing.color = current_color(frame.current_a, self._current_scale_a)
        p = max(frame.power_w, 0.0) / self._power_scale_w
        self.lamp.scale = 0.2 + 1.6 * math.sqrt(min(p, 1.0))
        if readout:
            self.readout.text = f"i = {frame.current_a:+.2f} A, P = {frame.power_w:.1f} W"
