"""Where everything sits on one tab's page: the main panel (its theme, the status line and the
controls' folders in their order), and the two panels on the right with their tabs — Bode and
PSD plots, E(t) with its cursor and the metrics, the energy flow, Paper, Explore, Strategies,
About.

:func:`build_main_panel` and :func:`build_views` return typed handles; the components fill
the folders and tabs with their own widgets (:mod:`app.dashboard.spine.session` assembles them).
"""

from __future__ import annotations

from dataclasses import dataclass

import viser
from viser import Icon

from app.dashboard.figures.bode import BODE_LAYOUT
from app.dashboard.figures.energy import ENERGY_LAYOUT
from app.dashboard.figures.plot_style import placeholder
from app.dashboard.figures.psd import PSD_LAYOUT
from app.dashboard.figures.voltage import VOLTAGE_ASPECT, VOLTAGE_LAYOUT
from app.dashboard.panels.controls import ModelFolders
from app.dashboard.sidetabs.about import about_markdown, misprint_markdown
from model.quoted_facts import ModelFacts

__all__ = ["MainPanel", "DashboardViews", "configure_page", "build_main_panel", "build_views"]


@dataclass(frozen=True)
class MainPanel:
    """The main (left) panel's status line and folders, in the page's order."""

    status: viser.GuiMarkdownHandle
    model: ModelFolders
    animation: viser.GuiFolderHandle
    compare: viser.GuiFolderHandle


@dataclass(frozen=True)
class DashboardViews:
    """Handles of every output element and tab of one tab's right panels."""

    bode: viser.GuiPlotlyHandle
    psd: viser.GuiPlotlyHandle
    voltage: viser.GuiPlotlyHandle
    cursor: viser.GuiHtmlHandle
    energy: viser.GuiPlotlyHandle
    metrics: viser.GuiMarkdownHandle
    paper: viser.GuiTabHandle
    explore: viser.GuiTabHandle
    strategies: viser.GuiTabHandle
    about: viser.GuiMarkdownHandle
    misprint: viser.GuiMarkdownHandle
    panels: tuple[viser.PanelHandle, ...]


def configure_page(gui: viser.GuiApi) -> None:
    """Theme and the main (controls) panel docked on the left."""
    gui.configure_theme(control_width="large", show_share_button=False, dark_mode=False)
    main = gui.main_panel
    main.dock_left()
    main.set_width(340)


def build_main_panel(gui: viser.GuiApi) -> MainPanel:
    """The status line and the controls' folders (empty: the components fill them); the
    buttons added after them follow at the panel's end."""
    status = gui.add_markdown("*starting…*")
    suspension = gui.add_folder("Suspension")
    road = gui.add_folder("Strategy and road")
    animation = gui.add_folder("Animation")
    compare = gui.add_folder("Compare")
    advanced = gui.add_folder("Advanced parameters", expand_by_default=False)
    return MainPanel(status, ModelFolders(suspension, road, advanced), animation, compare)


def build_views(gui: viser.GuiApi, facts: ModelFacts | None) -> DashboardViews:
    """Add the right-hand panels and their plots to one client's GUI.

    Parameters
    ----------
    gui : viser.GuiApi
        ``client.gui`` of a newly connected tab.
    facts : ModelFacts or None
        The model's numbers the About tab quotes (None while the server computes them).
    """
    # Place the panels before filling them: a placement after the plots re-mounts them.
    freq_panel = gui.add_panel()
    freq_panel.dock_right()
    freq_panel.set_width(520)
    time_panel = gui.add_panel()
    time_panel.dock_below(freq_panel)
    with freq_panel.add_tab("Frequency domain", icon=Icon.WAVE_SINE):
        bode = gui.add_plotly(placeholder(BODE_LAYOUT), aspect=0.82)
        psd = gui.add_plotly(placeholder(PSD_LAYOUT), aspect=0.9)
    with time_panel.add_tab("Time domain", icon=Icon.BOLT):
        voltage = gui.add_plotly(placeholder(VOLTAGE_LAYOUT), aspect=VOLTAGE_ASPECT)
        cursor = gui.add_html("")  # laid over the E(t) plot above it (voltage.cursor_html)
        metrics = gui.add_markdown("*computing…*")
    with time_panel.add_tab("Energy flow", icon=Icon.CHART_SANKEY):
        # its own tab: visible beside E(t), the Sankey diagram added ~8 ms to the median
        # slider → plot latency (bench_dashboard.py)
        energy = gui.add_plotly(placeholder(ENERGY_LAYOUT), aspect=0.6)
    paper = time_panel.add_tab("Paper", icon=Icon.FILE_TEXT)  # filled by the session
    explore = time_panel.add_tab("Explore", icon=Icon.CHART_DOTS)
    strategies = time_panel.add_tab("Strategies", icon=Icon.CHART_BUBBLE)
    with time_panel.add_tab("About the model", icon=Icon.INFO_CIRCLE):
        about = gui.add_markdown(about_markdown(facts))
        misprint = gui.add_markdown(misprint_markdown(None))  # filled by the session
    return DashboardViews(  # in the order of the fields
        bode, psd, voltage, cursor, energy, metrics, paper, explore, strategies, about,
        misprint, (freq_panel, time_panel),
    )  # fmt: skip
