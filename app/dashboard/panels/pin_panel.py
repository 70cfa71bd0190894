"""The "Compare" folder of one tab, built beside its callbacks: pin the design on screen as a
reference, clear the pin. Each click is one intent for the tab's owner; the pin's note and the
"Clear pin" button follow the state (:mod:`app.dashboard.spine.plan`)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import viser
from viser import Icon

from app.dashboard.state.tab import ClearPin, Intent, Outcome, PinDesign

__all__ = ["PinPanel"]


class PinPanel:
    """The pin's controls of one tab.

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
            self.pin = gui.add_button(
                "Pin as reference", icon=Icon.PIN, color="teal",
                hint="Keep this design (parameters, strategy, road, seed) and its results: every "
                "plot then shows them as grey ghosts, the readout the differences, the 3D view a "
                "second car",
            )  # fmt: skip
            self.clear = gui.add_button(
                "Clear pin", icon=Icon.PINNED_OFF, color="gray", disabled=True
            )
            self.info = gui.add_markdown("")

        def pin(_event: Any) -> None:
            dispatch(PinDesign())

        def clear(_event: Any) -> None:
            dispatch(ClearPin())

        self.pin.on_click(pin)
        self.clear.on_click(clear)
