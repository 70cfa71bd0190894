"""Files in and out of the page: the scenario JSON, the time-series CSV, uploaded roads.

Every parser here raises only its documented error type, with a message the page shows;
nothing else escapes whatever the upload holds. :class:`FilesPanel` is the tab's component of
the scenario and time-series buttons, built beside their callbacks.
"""

from __future__ import annotations

import io
from collections.abc import Callable
from typing import Any, Protocol

import viser
from viser import Icon

from app.dashboard.compute.pipeline import ControllerRun, TimeOutputs, dashboard_scenario
from app.dashboard.panels.specs import SCENARIO_HINT, SERIES_HINT, InputError
from model.roads.profiles import RoadProfile, load_profile_csv
from model.scenario import Scenario, ScenarioError, scenario_from_json, scenario_to_json
from model.timedomain.controllers import CONTROLLER_SHORT_LABELS
from model.timedomain.timeseries import write_time_series

__all__ = [
    "FilesPanel",
    "SCENARIO_FILE_NAME",
    "scenario_file",
    "series_file",
    "read_road_upload",
    "read_scenario_upload",
    "describe_profile",
]

SCENARIO_FILE_NAME = "emd-lab-scenario.json"


def scenario_file(scenario: Scenario) -> bytes:
    """The scenario as a JSON file (``emd-lab sim --scenario FILE`` reruns it)."""
    return scenario_to_json(scenario).encode()


def series_file(run: ControllerRun) -> tuple[str, bytes]:
    """(file name, CSV bytes) of a run's time series, columns of ``emd-lab sim --out``."""
    text = io.StringIO()
    write_time_series(text, run.series)
    name = f"emd-lab-{CONTROLLER_SHORT_LABELS[run.controller]}-time-series.csv"
    return name, text.getvalue().encode()


def read_road_upload(content: bytes, name: str) -> RoadProfile:
    """An uploaded road CSV as a profile.

    Raises
    ------
    model.roads.profiles.RoadProfileError
        For anything but a plausible ``distance_m,elevation_m`` / ``time_s,elevation_m`` file.
    """
    return load_profile_csv(content, name=name)


def read_scenario_upload(content: bytes) -> tuple[Scenario, Scenario]:
    """An uploaded scenario JSON: (the file's scenario, the run the dashboard will show).

    The dashboard simulates its own duration (10 s, or less on a short stored road) with the
    default settling time; the file's duration and settling time apply to ``emd-lab sim``.

    Raises
    ------
    ValueError
        :class:`model.scenario.ScenarioError` for an invalid file or a stored road too short
        for the dashboard's run.
    """
    scenario = scenario_from_json(content)
    shown = dashboard_scenario(
        scenario.params, scenario.controller, scenario.road, scenario.seed, scenario.profile
    )
    return scenario, shown


def describe_profile(profile: RoadProfile, source: str) -> str:
    """One markdown line about a loaded road: its name, samples and extent."""
    unit = "m" if profile.axis == "distance" else "s"
    return (
        f"Loaded **{profile.name}**{source}: {profile.x.size} samples over "
        f"{profile.x[-1] - profile.x[0]:.4g} {unit} ({profile.axis})."
    )


class ModelControls(Protocol):
    """What the files need of the model's controls
    (:class:`app.dashboard.panels.model_panel.ModelPanel`)."""

    def read(self) -> Scenario:
        """The scenario the controls hold (raises :class:`InputError`)."""

    def apply(self, scenario: Scenario) -> None:
        """Set every control from ``scenario`` (raises :class:`InputError`)."""

    def show_profile(self, profile: RoadProfile, source: str) -> None:
        """Describe a loaded road profile."""


class FilesPanel:
    """The scenario and time-series buttons of one tab.

    Parameters
    ----------
    gui : viser.GuiApi
        ``client.gui`` of the tab.
    client : viser.ClientHandle
        Receives the downloads.
    model : ModelControls
        The controls a scenario is read from and loaded into.
    shown : callable
        The time-domain result on screen, or None.
    report : callable
        Shows an error: the status line and a notification (``notify``), or the status only.
    """

    def __init__(
        self,
        gui: viser.GuiApi,
        client: viser.ClientHandle,
        model: ModelControls,
        shown: Callable[[], TimeOutputs | None],
        report: Callable[[str, bool], None],
    ) -> None:
        self._client, self._model, self._shown, self._report = client, model, shown, report
        self.download = gui.add_button(
            "Download scenario (JSON)", icon=Icon.DOWNLOAD, color="gray",
            hint="Parameters, strategy and road of this tab; rerun it with "
            "`emd-lab sim --scenario FILE`",
        )  # fmt: skip
        self.series = gui.add_button(
            "Download time series (CSV)", icon=Icon.FILE_DOWNLOAD, color="gray", hint=SERIES_HINT
        )
        self.upload = gui.add_upload_button(
            "Load scenario (JSON)", icon=Icon.FILE_UPLOAD, color="gray",
            mime_type=".json,application/json", hint=SCENARIO_HINT,
        )  # fmt: skip
        self.info = gui.add_markdown("")
        self.download.on_click(self._on_download)
        self.series.on_click(self._on_series)
        self.upload.on_upload(self._on_upload)

    def _on_download(self, _event: Any) -> None:
        """Send this tab's scenario as JSON (``emd-lab sim --scenario FILE`` reruns it)."""
        try:
            scenario = self._model.read()
        except InputError as exc:
            self._report(f"cannot write the scenario — {exc}", False)
            return
        self._client.send_file_download(
            SCENARIO_FILE_NAME, scenario_file(scenario), save_immediately=True
        )

    def _on_series(self, _event: Any) -> None:
        """Send the animated strategy's time series (the run on screen) as CSV."""
        result = self._shown()
        if result is None:
            self._report("no time-domain result yet: wait for “up to date”", True)
            return
        name, data = series_file(result.run)
        self._client.send_file_download(name, data, save_immediately=True)

    def _on_upload(self, _event: Any) -> None:
        """Load a scenario JSON: validate it completely, then set every control."""
        uploaded = self.upload.value
        name = uploaded.name or "scenario"
        try:
            scenario, shown = read_scenario_upload(bytes(uploaded.content))
            self._model.apply(scenario)
        except (ScenarioError, InputError) as exc:
            message = f"Scenario {name} rejected — {exc}"
            self.info.content = f"**⚠ {message}.** Nothing was changed."
            self._report(message, True)
            return
        notes = []
        if scenario.profile is not None:
            self._model.show_profile(scenario.profile, f" from {name}")
            notes.append(f"its road profile {scenario.profile.name}")
        if abs(scenario.duration_s - shown.duration_s) > 1e-9 or scenario.settle != shown.settle:
            notes.append(
                f"the dashboard simulates {shown.duration_s:g} s with metrics after "
                f"{shown.settle:g} s (the file's {scenario.duration_s:g} s / "
                f"{scenario.settle:g} s apply to `emd-lab sim --scenario`)"
            )
        extra = f" — {'; '.join(notes)}" if notes else ""
        self.info.content = f"Loaded scenario **{name}**{extra}."
