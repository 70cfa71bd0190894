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

import math
from typing import Any, Literal, TypedDict

import numpy as np
import viser

from app.dashboard.compute.pipeline import ControllerRun
from app.dashboard.scene.geometry import (
    PINNED_ROAD_HALF_WIDTH,
    ROAD_HALF_WIDTH,
    Frame,
    current_color,
    helix_points,
    helix_tube,
    road_geometry,
    zigzag_ribbon,
)

__all__ = ["QuarterCarScene"]

WHEEL_RADIUS = 0.30
HUB_Z = WHEEL_RADIUS  # static hub height above the road [m]
EMD_Z = 0.62  # static centre of the EMD mass
BODY_Z = 1.10  # static centre of the sprung body
BODY_HALF_H = 0.14
HUB_TOP = 0.08  # spring seats above the hub
EMD_HALF_H = 0.05
EMD_X = 0.20  # EMD column (+x), suspension spring at −x
SPRING_X = -0.20


# Cheap in software WebGL (SwiftShader): shadows would cost a shadow-map pass per frame, and
# the toon material is lighter per pixel than the default physically based one.
class _Surface(TypedDict):
    cast_shadow: bool
    receive_shadow: bool
    material: Literal["standard", "toon3", "toon5"]


_CHEAP_SURFACE: _Surface = {"cast_shadow": False, "receive_shadow": False, "material": "toon5"}


def add_lights(scene: viser.SceneApi) -> None:
    """The scene's lights, once per tab (cheap in software WebGL).

    The default image-based environment map costs ~25 ms per frame in software WebGL; a
    hemisphere light plus one directional light look nearly the same.
    """
    scene.configure_environment_map(None)
    scene.configure_default_lights(enabled=False, cast_shadow=False)
    scene.add_light_hemisphere(
        "/hemisphere", sky_color=(255, 255, 255), ground_color=(120, 120, 130), intensity=1.6
    )
    scene.add_light_directional("/sun", intensity=2.0, position=(1.5, -3.0, 4.0))


class QuarterCarScene:
    """Scene nodes of one quarter car (and its road) in a client's scene, and their update.

    Parameters
    ----------
    scene : viser.SceneApi
        The client's own scene (``client.scene``).
    root : str
        Scene path of this car (``"/car"``; ``"/pinned"`` for the pinned reference).
    y_offset_m : float
        Lateral place of the car and its road strip [m] (the pinned car sits beside).
    opacity : float
        1 for the car, below 1 for a translucent one.
    title : str
        Label over the body (empty for none).
    detailed : bool
        All parts (the car the user moves). False for the pinned reference: its masses, flat
        zigzag springs and motor housing on a lane of road just wider than its tyre (no rim, hub
        box, rod, lamp, road wall or stripes, no part labels or current readout). Software
        WebGL pays in every frame for each pixel drawn (a full-width road strip across the view
        is the dearest part), each part, each triangle (a coiled spring tube has ~1000) and
        each label.
    """

    def __init__(
        self,
        scene: viser.SceneApi,
        root: str = "/car",
        y_offset_m: float = 0.0,
        opacity: float = 1.0,
        title: str = "",
        detailed: bool = True,
    ) -> None:
        self._scene = scene
        self._root = root
        self._exaggeration = 1.0
        self._current_scale_a = 1.0
        self._power_scale_w = 1.0
        self._road_nodes: list[viser.MeshHandle] = []
        self._road_key: object = None
        self._detailed = detailed
        self._surface: dict[str, Any] = {**_CHEAP_SURFACE}
        if opacity < 1.0:
            self._surface["opacity"] = opacity
        self.frame = scene.add_frame(root, show_axes=False, position=(0.0, y_offset_m, 0.0))
        self.road = scene.add_frame(f"{root}/road", show_axes=False)
        self._add_wheel(opacity)
        self._add_emd()
        self._add_body(title)

    def _add_wheel(self, opacity: float) -> None:
        """The wheel (tyre, rim, hub) and the three springs standing on it."""
        s, r, detailed = self._scene, self._root, self._detailed
        self.wheel = s.add_frame(f"{r}/wheel", show_axes=False, position=(0.0, 0.0, HUB_Z))
        q_wheel = (math.cos(math.pi / 4), math.sin(math.pi / 4), 0.0, 0.0)  # axis along y
        tyre = {**self._surface, "opacity": 0.45 * opacity}
        s.add_cylinder(f"{r}/wheel/tyre", radius=WHEEL_RADIUS, height=0.20, color=(45, 45, 50),
                       wxyz=q_wheel, radial_segments=40 if detailed else 20, **tyre)  # fmt: skip
        if detailed:
            s.add_cylinder(f"{r}/wheel/rim", radius=0.15, height=0.21, color=(170, 170, 180),
                           wxyz=q_wheel, **self._surface)  # fmt: skip
            s.add_box(f"{r}/wheel/hub_mass", color=(230, 120, 30),
                      dimensions=(0.62, 0.16, 0.10), position=(0.0, 0.0, HUB_TOP - 0.05),
                      **self._surface)  # fmt: skip
        seat = (SPRING_X, 0.0, HUB_TOP)
        self.tyre_spring = self._spring(
            f"{r}/wheel/tyre_spring", 5, 0.045, -1.0, color=(200, 90, 20),
            position=(0.0, -0.16, 0.0), rest_length=HUB_Z,
        )  # fmt: skip
        self.ks_spring = self._spring(
            f"{r}/wheel/ks_spring", 7, 0.07, 1.0, color=(40, 150, 60),
            position=seat, rest_length=BODY_Z - BODY_HALF_H - HUB_Z - HUB_TOP,
        )  # fmt: skip
        self.ka_spring = self._spring(
            f"{r}/wheel/ka_spring", 5, 0.045, 1.0, color=(130, 60, 170),
            position=(EMD_X, 0.0, HUB_TOP), rest_length=EMD_Z - EMD_HALF_H - HUB_Z - HUB_TOP,
        )  # fmt: skip

    def _add_emd(self) -> None:
        """The EMD mass with the motor housing (its colour: the current) and the lamp."""
        s, r = self._scene, self._root
        self.emd = s.add_frame(f"{r}/emd", show_axes=False, position=(EMD_X, 0.0, EMD_Z))
        s.add_box(f"{r}/emd/mass", color=(120, 80, 160), dimensions=(0.14, 0.14, 2 * EMD_HALF_H),
                  **self._surface)  # fmt: skip
        self.housing = s.add_cylinder(
            f"{r}/emd/housing", radius=0.05, height=0.24, color=current_color(0.0, 1.0),
            position=(0.0, 0.0, EMD_HALF_H + 0.12), **self._surface,
        )  # fmt: skip
        self.lamp = (
            s.add_icosphere(
                f"{r}/emd/lamp", radius=0.035, color=(255, 190, 0),
                position=(0.0, -0.09, EMD_HALF_H + 0.12), scale=0.2, **self._surface,
            )
            if self._detailed
            else None
        )  # fmt: skip

    def _add_body(self, title: str) -> None:
        """The sprung body with its rod, and the labels."""
        s, r, detailed = self._scene, self._root, self._detailed
        self.body = s.add_frame(f"{r}/body", show_axes=False, position=(0.0, 0.0, BODY_Z))
        s.add_box(f"{r}/body/shell", color=(70, 120, 180), dimensions=(1.0, 0.6, 2 * BODY_HALF_H),
                  **self._surface)  # fmt: skip
        if detailed:
            s.add_cylinder(f"{r}/body/rod", radius=0.016, height=0.34, color=(200, 200, 210),
                           position=(EMD_X, 0.0, -BODY_HALF_H - 0.17),
                           **self._surface)  # fmt: skip
        labels = [(f"{r}/body/title", title, (-0.5, 0.0, BODY_HALF_H + 0.12))] if title else []
        if detailed:
            labels += [
                (f"{r}/body/label", "sprung mass m_s", (-0.5, -0.32, BODY_HALF_H)),
                (f"{r}/emd/label", "EMD: mass m_EMD + motor", (0.09, -0.08, 0.0)),
                (f"{r}/wheel/label", "wheel m_u", (-0.32, -0.1, 0.0)),
                (f"{r}/wheel/ks_label", "k_s", (SPRING_X - 0.09, -0.08, 0.35)),
                (f"{r}/wheel/ka_label", "k_a", (EMD_X + 0.06, -0.05, 0.14)),
                (f"{r}/wheel/kt_label", "k_t (tyre)", (0.06, -0.18, -0.2)),
            ]
        for name, text, pos in labels:
            s.add_label(name, text, position=pos, font_screen_scale=0.8)
        self.readout = (
            s.add_label(
                f"{r}/emd/readout", "i = 0 A", position=(0.09, -0.08, 0.3), font_screen_scale=0.8
            )
            if detailed
            else None
        )

    def remove(self) -> None:
        """Take this car and its road out of the scene."""
        for node in self._road_nodes:
            node.remove()
        self._road_nodes = []
        self.frame.remove()

    def _spring(
        self,
        name: str,
        coils: int,
        radius: float,
        direction: float,
        color: tuple[int, int, int],
        position: tuple[float, float, float],
        rest_length: float,
    ) -> viser.MeshHandle:
        """A spring of unit length, drawn with a z scale equal to its length: a coiled tube,
        or a flat zigzag on the light car."""
        if self._detailed:
            centre = helix_points(coils=coils, radius=radius, direction=direction)
            verts, faces = helix_tube(centre, wire_radius=0.006, rest_length=rest_length)
        else:
            verts, faces = zigzag_ribbon(coils=coils, radius=radius, direction=direction)
        return self._scene.add_mesh_simple(
            name, verts, faces, color=color, position=position,
            scale=(1.0, 1.0, rest_length), **self._surface,
        )  # fmt: skip

    @property
    def exaggeration(self) -> float:
        """Factor applied to every displacement in the view [-]."""
        return self._exaggeration

    def set_run(
        self, run: ControllerRun, speed_m_s: float, exaggeration: float, road_key: object
    ) -> None:
        """Show a new run: rebuild the road if it changed, set the colour scales."""
        self._current_scale_a = max(float(np.max(np.abs(run.series.current_a))), 1e-6)
        self._power_scale_w = max(float(np.max(np.abs(run.power_w))), 1e-6)
        if road_key != self._road_key:
            for node in self._road_nodes:
                node.remove()
            half_width = ROAD_HALF_WIDTH if self._detailed else PINNED_ROAD_HALF_WIDTH
            surface, wall, stripes = road_geometry(run, speed_m_s, half_width)
            parts = [("surface", surface, (120, 120, 125))]
            if self._detailed:
                parts += [("wall", wall, (70, 70, 75)), ("stripes", stripes, (250, 250, 250))]
            k = float(exaggeration)
            s = self._scene
            self._road_nodes = [
                s.add_mesh_simple(
                    f"{self._root}/road/{name}",
                    verts,
                    faces,
                    color=color,
                    side="double",
                    scale=(1.0, 1.0, k),
                    **_CHEAP_SURFACE,
                )
                for name, (verts, faces), color in parts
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
        if self.lamp is not None:
            p = max(frame.power_w, 0.0) / self._power_scale_w
            self.lamp.scale = 0.2 + 1.6 * math.sqrt(min(p, 1.0))
        if readout and self.readout is not None:
            self.readout.text = f"i = {frame.current_a:+.2f} A, P = {frame.power_w:.1f} W"
