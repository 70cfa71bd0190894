"""Text of the dashboard's "About the model" tab (markdown): equations, sliders, resolved notes.

Every number or direction it states comes from :func:`model.quoted_facts.model_facts` (computed from
the model once per server) or from the model's own tables (which strategy uses which
parameter); nothing is typed in by hand. The note on the paper's Eq. 19 misprint
(:func:`misprint_markdown`, shown by :class:`MisprintNote`) quotes
:func:`model.paper.misprint.eq19_effect` of the Paper tab's runs (computed once per server and
cached on disk, :mod:`app.paper.data`) and the C7 verdicts judged from them: the page
simulates nothing for it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING

import viser

from app.dashboard.figures.bode import COHERENCE_MIN
from app.dashboard.panels.specs import strategy_label
from model.frequency.modified_model import MODIFIED_ORDER
from model.frequency.paper_model import transfer_polynomials
from model.frequency.performance import RI_BAND_HZ
from model.paper.misprint import Eq19Effect, eq19_effect
from model.paper.statistics import Interval
from model.paper.verdicts import Claim
from model.params import SuspensionParams
from model.quoted_facts import KA_SOFT_N_M, LI_SPREAD_LIMIT, ModelFacts
from model.roads.spectrum import road_spectrum
from model.roads.synthesis import SYNTHESIS_BAND_CYCLES_M
from model.timedomain.controllers import CONTROLLER_SHORT_LABELS, IGNORED_PARAMS

if TYPE_CHECKING:  # annotations only: the Paper tab's data are the session's
    from app.paper.data import PaperData

__all__ = ["about_markdown", "misprint_markdown", "MisprintNote", "NO_PAPER", "PAPER_PENDING"]

_MODEL = """
### The model

A quarter car: body m_s on the suspension spring k_s and the electromagnetic damper (EMD), wheel
m_u on the tyre k_t. The EMD is a DC motor turned by a ball screw: its force is

```
f = −Φ i − c_e ż_su − I_e z̈_su                      (Eq. 2, 3)
L_i di/dt + R i = Φ ż_su                             (Eq. 4)
```

so that electrically it damps with about c = Φ²/R: **a larger R gives less damping**.

**Two linear models in the frequency domain.** *Section 2 PEMSS* (the paper's; solid in the
Bode plot): the EMD mass sits on the wheel, no series spring, order {paper_order} (Eq. 1–9).
*The modified model* (dashed): the system the time simulation integrates, k_a in series under
the EMD with m_EMD between them, at a fixed R with the capacitor's back-EMF neglected (E = 0,
docs/model.md §2b), order {modified_order}. k_a moves only the second. Output PSDs are G = |H(jω)|² G_zg(ω)
(Eq. 10) with the ISO 8608 road G_zg(ω) = C_sp/(2πv) · ((ω/2π)/v)^(−N) (Eq. 11); the ride index
RI is the ISO 2631-1 W_k-weighted r.m.s. body acceleration over {ri_band}. The dots in the
Bode plot are H1–H3 estimated from the animated strategy's run, Ĥ = P_zg,x/P_zg,zg, where the
coherence γ² > {coherence:g}: there the run behaves like a linear system.

**Semi-active modified suspension (SAEMSS), time domain** (Section 3, Eq. 12): the circuit
charges a capacitor c_cap through a rectifier:

```
regeneration:  L_i di/dt = Φ ż_sE − R i − E sgn(ż_sE),  dE/dt = i sgn(ż_sE)/c_cap
dissipation:   L_i di/dt = Φ ż_sE − R i,               dE/dt = 0          (Eq. 13–16)
```

The circuit regenerates when Φ|ż_sE| ≥ E **and** i·sgn(ż_sE) ≥ 0, otherwise it dissipates; E
never decreases (the capacitor is never drained through the bridge). When the coil current,
which lags ż_sE by about L_i/R, still flows against the rectified polarity, the circuit is in
dissipation mode. This is the paper's two-mode model with a guard, not a full diode-bridge
model: a real bridge switches on the sign of i and charges with |i|. The switches of the
controllers and of the circuit mode are located inside the integration step.

Controllers set R(t): **PEMSS** fixed R; **SAEMSS-A on-off hybrid** R = α R_s + (1 − α) R_g,
skyhook part R_s = R_min if ż_s ż_su ≥ 0 else R_max, groundhook part R_g = R_min if
−ż_u ż_su ≥ 0 else R_max (Eq. 17–18); **SAEMSS-B continuous skyhook** R = clip(R_c ż_s/ż_su,
R_min, R_max) if ż_s ż_su ≥ 0 else R_max (Eq. 19, as printed: a misprint, see the note at the
end).
"""

_NOTES = """
### Where the paper is ambiguous, and what this model does

- Eq. 4 prints the motor constant as "d": it is Φ.
- The numerators of Eq. 6–8 are garbled; H1–H3 are derived from Eq. 1–5. The paper's 6th-order
  denominator (Eq. 9) equals the minimal 5th-order one times (L_i s + R), a cancelled factor.
- In Section 2 the EMD mass ({m_emd:g} kg) is added to the wheel; in Section 3 it is its own
  body.
- The paper writes dE/dt = i/c_cap; with the rectifier the capacitor current is i·sgn(ż_sE),
  otherwise it would discharge on every rebound stroke (the rule above).
- In the control laws ż_su = ż_s − ż_u as printed, even in the modified model.
- The paper's measured road (Fig. 12) is not published: ISO 8608 synthesised roads (random
  phases from a seed, {band} cycles/m), event roads or an uploaded CSV stand in for it.
- "Max of G_Zsu / G_Zug" are peak values over frequency of the PSDs of Eq. 10, per rad/s.
- The time simulation starts at rest with E = 0 and the road shifted so that z_g(0) = 0.
"""


def _only(name: str) -> str:
    """Which strategies use parameter ``name`` (from the controllers' own table)."""
    users = [
        CONTROLLER_SHORT_LABELS[c] for c, ignored in IGNORED_PARAMS.items() if name not in ignored
    ]
    return ", ".join(users) + " only"


def _slider_table(f: ModelFacts) -> str:
    p = SuspensionParams()
    n = road_spectrum("smooth-highway").waviness
    ka_ri = "raises" if f.ka_soft_ri_m_s2 > f.ka_paper_ri_m_s2 else "lowers"
    ka_e = "raises" if f.ka_soft_energy_j > f.ka_paper_energy_j else "lowers"
    rows = [
        ("R [Ω]", "circuit resistance of the passive EMD; damping ≈ Φ²/R",
         f"Section 2 RI is lowest at R = {f.r_best_ohm:.2g} Ω (smooth highway, 72 km/h)"),
        ("L_i [mH]", "coil inductance; electrical time constant L_i/R",
         f"the RI varies by less than {LI_SPREAD_LIMIT:.0%} over 0.5 mH … "
         f"{f.li_matters_above_h * 1e3:.3g} mH and by more above (Section 2, 36–144 km/h)"),
        ("k_a [kN/m]", "spring in series with the EMD (modified model only)",
         f"k_a = {KA_SOFT_N_M / 1e3:g} instead of {p.ka / 1e3:g} kN/m {ka_ri} the simulated "
         f"PEMSS RI ({f.ka_paper_ri_m_s2:.3g} → {f.ka_soft_ri_m_s2:.3g} m/s²) and {ka_e} the "
         f"harvest ({f.ka_paper_energy_j:.3g} → {f.ka_soft_energy_j:.3g} J; ISO C, 72 km/h, "
         "10 s, seed 0)"),
        ("α [–]", "skyhook share of the on-off hybrid law (1 = skyhook, 0 = groundhook)",
         _only("alpha")),
        ("R_c [Ω]", "gain of the continuous skyhook law, R_min < R_c < R_max", _only("R_c")),
        ("speed [km/h]", "vehicle speed; the road PSD scales with v^(N−1)",
         f"RI grows as v^((N−1)/2) = v^{(n - 1) / 2:.3g}: ×{f.ri_speed_ratio:.3g} from 72 to "
         "144 km/h (Section 2, smooth highway)"),
    ]  # fmt: skip
    lines = ["| control | physical meaning | what the model gives |", "|---|---|---|"]
    lines += [f"| {a} | {b} | {c} |" for a, b, c in rows]
    return "\n".join(lines)


def about_markdown(facts: ModelFacts | None) -> str:
    """The About tab's text (markdown); without ``facts`` (still computing) the slider table
    says so."""
    table = (
        _slider_table(facts)
        if facts is not None
        else "*the model's numbers for this table are being computed…*"
    )
    excess = ""
    if facts is not None:
        lo, hi = facts.back_emf_excess_range
        excess = (
            "\n\n**Why the simulated PEMSS differs from the modified model.** While it "
            "regenerates the circuit current is (Φ v − E)/R, not Φ v/R: the capacitor's "
            "back-EMF lowers the current and the damping. On ISO C at 72 km/h over 60 s the "
            f"simulated PEMSS RI is {facts.back_emf_excess:+.1%} above the E = 0 value (seeds "
            f"{lo:+.1%} … {hi:+.1%})."
        )
    p = SuspensionParams()
    model = _MODEL.format(
        paper_order=transfer_polynomials(p).den.size - 1,
        modified_order=MODIFIED_ORDER,
        ri_band=f"{RI_BAND_HZ[0]:g}–{RI_BAND_HZ[1]:g} Hz",
        coherence=COHERENCE_MIN,
    )
    lo_n, hi_n = SYNTHESIS_BAND_CYCLES_M
    notes = _NOTES.format(m_emd=p.m_emd, band=f"{lo_n:g}–{hi_n:g}")
    return f"{model}{excess}\n\n### What each slider does\n\n{table}\n{notes}"


# ---------------------------------------------------------------------------- Eq. 19 misprint
_MISPRINT = """
### The paper's Eq. 19 is a misprint of skyhook

Skyhook wants the damping c ≈ Φ²/R to follow c_sky ż_s/ż_su, i.e. **R = R_c ż_su/ż_s** (the
physical skyhook); the paper's Eq. 19 sets **R = R_c ż_s/ż_su**, inverted: it *lowers* the
damping when the body moves fast against the stroke. The dashboard keeps Eq. 19 as printed
(strategy "{printed}") and has the physical law beside it ("{physical}", docs/model.md §3c).
"""
NO_PAPER = (
    "*Its computed effect comes from the Paper tab's runs, which this server does not compute.*"
)
PAPER_PENDING = (
    "*Its computed effect: waiting for the Paper tab's runs (computed once per server)…*"
)


def _mean(i: Interval) -> str:
    return f"{i.estimate:.4g} [{i.low:.4g}, {i.high:.4g}]"


def _ratio(i: Interval) -> str:
    return f"{i.estimate:+.1%} [{i.low:+.1%}, {i.high:+.1%}]"


def _c7_verdicts(claims: Sequence[Claim]) -> str:
    parts = {p.part: p.verdict for c in claims if c.key == "C7" for p in c.parts}
    printed, physical = parts.get("RI"), parts.get("RI (physical skyhook)")
    if printed is None or physical is None:
        return ""
    return (
        f" The paper's C7 for the RI (the on-off hybrid rides better than the continuous "
        f"skyhook), judged on the same runs: **{printed}** against Eq. 19 as printed, "
        f"**{physical}** against the physical law."
    )


def misprint_markdown(
    effect: Eq19Effect | None, claims: Sequence[Claim] = (), pending: str = PAPER_PENDING
) -> str:
    """The note on the Eq. 19 misprint with its computed effect (``pending`` without one)."""
    head = _MISPRINT.format(
        physical=strategy_label("skyhook-physical"), printed=strategy_label("skyhook")
    )
    if effect is None:
        return f"{head}\n{pending}"
    e = effect
    rows = [
        ("Eq. 19 as printed (SAEMSS-B)", _mean(e.printed)),
        ("physical skyhook, R = R_c ż_su/ż_s", _mean(e.physical)),
        ("passive EMD (PEMSS, R = 5.5 Ω)", _mean(e.passive)),
    ]
    table = "\n".join(["| law | RI [m/s²] |", "|---|---|", *(f"| {a} | {b} |" for a, b in rows)])
    return (
        f"{head}\n**Its computed effect** — simulations of the Paper tab on ISO {e.road} roads at "
        f"{e.speed_m_s * 3.6:.4g} km/h, {len(e.seeds)} road seeds (mean RI with its 95 % "
        f"t-interval over the roads):\n\n{table}\n\nOn the same roads the physical law's RI "
        f"is {_ratio(e.physical_vs_printed)} against Eq. 19 as printed and "
        f"{_ratio(e.physical_vs_passive)} against the passive EMD (paired geometric-mean "
        f"ratios, 95 % intervals).{_c7_verdicts(claims)}"
    )


class MisprintNote:
    """The About tab's note on the Eq. 19 misprint: filled once the Paper tab's data are ready.

    Parameters
    ----------
    handle : viser.GuiMarkdownHandle
        Where the note goes.
    paper : PaperData or None
        The server's shared paper data (None: the server computes none).
    """

    def __init__(self, handle: viser.GuiMarkdownHandle, paper: PaperData | None) -> None:
        self._handle, self._paper = handle, paper
        self._cancel: Callable[[], None] = lambda: None
        if paper is None:
            handle.content = misprint_markdown(None, pending=NO_PAPER)
        else:
            self._cancel = paper.subscribe(self._show)

    def _show(self) -> None:
        results = None if self._paper is None else self._paper.get()
        if results is None or "runs" not in results.tables:
            why = (self._paper.error if self._paper is not None else None) or "no runs"
            self._handle.content = misprint_markdown(None, pending=f"*Not computed: {why}.*")
            return
        try:
            effect = eq19_effect(results.tables["runs"])
        except ValueError as exc:
            self._handle.content = misprint_markdown(None, pending=f"*Not computed: {exc}.*")
            return
        self._handle.content = misprint_markdown(effect, results.claims)

    def close(self) -> None:
        """Stop waiting for the paper's data (on disconnect)."""
        self._cancel()
