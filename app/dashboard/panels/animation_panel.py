"""The animation's controls of one tab, built beside their callbacks: play/pause, rate, time,
motion exaggeration.

Each user event becomes one intent for the tab's owner; the page then follows the state (the
play button's label, the time slider while playing) through programmatic changes, which
produce no intent (:func:`app.dashboard.panels.specs.user_only`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import viser
from viser import Icon

from app.dashboard.panels.specs import user_only
from app.dashboard.state.tab import (
    DEFAULT_EXAGGERATION,
    DEFAULT_RATE,
    RATE_OPTIONS,
    Intent,
    Outcome,
    Seek,
    SetExaggeration,
    SetRate,
    TogglePlaying,
)

__all__ = ["AnimationPanel"]


class AnimationPanel:
    """The animation folder of one tab.

    Parameters
    ----------
    gui : viser.GuiApi
        ``client.gui`` of the tab.
    folder : viser.GuiFolderHandle
        Where the controls go.
    dispatch : callable
        Hands an intent to the tab's owner.
    """

    def __init__(
        self,
        gui: viser.GuiApi,
        folder: viser.GuiFolderHandle,
        dispatch: Callable[[Intent], Outcome],
    ) -> None:
        with folder:
            self.play = gui.add_button(
                "Pause", icon=Icon.PLAYER_PAUSE, hint="Play or pause the animation"
            )
            self.rate = gui.add_dropdown(
                "playback rate", tuple(RATE_OPTIONS), initial_value=DEFAULT_RATE,
                hint="Animation speed relative to real time",
            )  # fmt: skip
            self.time = gui.add_slider(
                "time [s]", min=0.0, max=10.0, step=0.01, initial_value=0.0,
                hint="Animation time; drag to scrub (pauses the animation)",
            )  # fmt: skip
            self.exaggeration = gui.add_slider(
                "motion exaggeration [×]", min=1.0, max=50.0, step=1.0,
                initial_value=DEFAULT_EXAGGERATION,
                hint="Every displacement (road, wheel, EMD, body) is drawn this many times larger",
            )  # fmt: skip

        def rate(_event: Any) -> None:
            dispatch(SetRate(RATE_OPTIONS[self.rate.value]))

        def seek(_event: Any) -> None:
            dispatch(Seek(float(self.time.value)))

        def exaggerate(_event: Any) -> None:
            dispatch(SetExaggeration(float(self.exaggeration.value)))

        def toggle(_event: Any) -> None:
            dispatch(TogglePlaying())

        self.play.on_click(toggle)
        self.rate.on_update(user_only(rate))
        self.time.on_update(user_only(seek))
        self.exaggeration.on_update(user_only(exaggerate))
