"""The parameter, strategy and road controls of one tab, built beside their callbacks.

:class:`ModelPanel` builds the handles (:func:`app.dashboard.panels.controls.build_model_handles`)
and wires them: a user's change is read into a scenario (cheap, in the callback) and handed
to the tab's owner as one intent, :class:`~app.dashboard.state.tab.SetInputs`; a programmatic
change (the R_c slider following R_min/R_max, a loaded scenario setting every control) fires
the handles' callbacks with ``event.client`` None and produces none — :meth:`ModelPanel.apply`
hands over one intent at the end instead. The uploaded road profile is the panel's.
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

import viser

from app.dashboard.panels.controls import (
    ModelFolders,
    ModelHandles,
    build_model_handles,
    read_scenario,
    set_controls,
    set_parameters,
)
from app.dashboard.panels.files import describe_profile, read_road_upload
from app.dashboard.panels.specs import ROAD_OPTIONS, InputError, label_of, set_value, user_only
from app.dashboard.state.tab import Intent, Outcome, Reject, SetInputs
from model.params import SuspensionParams
from model.roads.profiles import RoadProfile, RoadProfileError
from model.scenario import PROFILE_ROAD, Scenario

__all__ = ["ModelPanel"]

_PROFILE_LABEL = label_of(ROAD_OPTIONS, PROFILE_ROAD)


class ModelPanel:
    """The model's controls of one tab (see the module docstring).

    Parameters
    ----------
    gui : viser.GuiApi
        ``client.gui`` of the tab.
    folders : ModelFolders
        Where the controls go.
    dispatch : callable
        Hands an intent to the tab's owner.
    notify : callable
        Shows a rejected input as a notification.
    """

    def __init__(
        self,
        gui: viser.GuiApi,
        folders: ModelFolders,
        dispatch: Callable[[Intent], Outcome],
        notify: Callable[[str], None],
    ) -> None:
        self.handles: ModelHandles = build_model_handles(gui, folders)
        self._dispatch = dispatch
        self._notify = notify
        self._profile: RoadProfile | None = None
        self._lock = threading.Lock()
        self._connect()

    def _connect(self) -> None:
        h = self.handles

        def changed(_event: Any) -> None:
            self.submit()

        def r_range(_event: Any) -> None:
            h.follow_r_range()  # programmatic: no intent of its own
            self.submit()

        def road(_event: Any) -> None:
            h.follow_road()
            self.submit()

        for name, handle in h.numeric().items():
            handle.on_update(user_only(r_range if name in ("R_min", "R_max") else changed))
        h.strategy.on_update(user_only(changed))
        h.seed.on_update(user_only(changed))
        for box in h.events.values():
            box.on_update(user_only(changed))
        h.road.on_update(user_only(road))
        h.upload.on_upload(self._on_road_upload)
        h.reset.on_click(lambda _event: self.apply_parameters(SuspensionParams()))

    def read(self) -> Scenario:
        """The scenario the controls hold.

        Raises
        ------
        InputError
            For an out-of-range entry or inconsistent parameters (the message says which).
        """
        return read_scenario(self.handles, self._profile)

    def submit(self) -> None:
        """Hand the controls' scenario (or why they hold none) to the owner. Cheap."""
        with self._lock:  # reads and intents in one order: the newest read wins
            try:
                intent = SetInputs(self.read())
            except InputError as exc:
                intent = SetInputs(None, str(exc))
            self._dispatch(intent)

    def apply(self, scenario: Scenario) -> None:
        """Set every model control from ``scenario`` and submit once (a loaded scenario, a
        paper figure, a design of a study).

        Raises
        ------
        InputError
            If a value does not fit its control; nothing is changed then.
        """
        set_controls(self.handles, scenario)  # checks before it sets
        if scenario.profile is not None:
            self._profile = scenario.profile
        self.submit()

    def apply_parameters(self, params: SuspensionParams) -> None:
        """Every parameter control from ``params`` (strategy and road stay), one submit."""
        set_parameters(self.handles, params)
        self.submit()

    def show_profile(self, profile: RoadProfile, source: str) -> None:
        """Describe a loaded road profile under the road controls."""
        self.handles.road_info.content = describe_profile(profile, source)

    def _on_road_upload(self, _event: Any) -> None:
        uploaded = self.handles.upload.value
        name = uploaded.name or "uploaded CSV"
        try:
            profile = read_road_upload(bytes(uploaded.content), name)
        except RoadProfileError as exc:
            message = f"Road CSV rejected — {exc}"
            self._dispatch(Reject(message))
            self._notify(message)
            return
        self._profile = profile
        self.show_profile(profile, "")
        set_value(self.handles.road, _PROFILE_LABEL)
        self.handles.follow_road()
        self.submit()
