"""docs/model.md against the model: every number the page states is parsed from it and
recomputed from the code, and every ``docs/model.md §X`` cited in the repository names a section
of it.

How a number is checked: a fact is a pattern of the page's own sentence with one group per
number; the printed number must equal the computed one to its printed precision (half a unit of
its last digit), or, for a bound ("to a relative 1e-15"), hold as a bound. Tables are read row by
row: Table 1 against ``SuspensionParams``, the W_k table against ``wk_magnitude``, the ISO
classes against ``ISO_CLASSES``, every ``model.x.NAME`` row against that constant, the strategy
rows against simulations. A last test fails if the page states a number (a decimal, a number in
scientific notation, or an integer of three or more digits) that no check covers.
"""

from __future__ import annotations

import importlib
import inspect
import math
import re
from collections.abc import Callable, Iterator
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from model import limits
from model.defaults import SYNTHESISED_SETTLE_S
from model.frequency import quadrature, weighting
from model.frequency.modified_model import modified_polynomials
from model.frequency.paper_model import paper_denominator_eq9, transfer_polynomials
from model.frequency.performance import psd_peaks, ride_index
from model.paper import claims_frequency, claims_time, plan
from model.paper.configurations import CONFIGURATIONS
from model.params import PARAM_UNITS, SuspensionParams
from model.quoted_facts import BACK_EMF_DURATION_S, BACK_EMF_SEEDS, model_facts
from model.roads import content, events, profiles, synthesis
from model.roads.spectrum import ISO_CLASSES, ISO_N0, RoadSpectrum, road_spectrum
from model.scenario import Scenario
from model.studies import inputs
from model.timedomain import convergence, simulate
from tests import test_road_content as road_content

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "model.md"
TEXT = DOC.read_text(encoding="utf-8")
NUM = r"(-?\d+(?:\.\d+)?(?:e-?\d+)?)"
P = SuspensionParams()
_COVERED: list[tuple[int, int]] = []


def agrees(printed: str, value: float) -> bool:
    """``printed`` equals ``value`` rounded to the printed precision."""
    m = re.fullmatch(r"-?\d+(?:\.(\d+))?(?:e(-?\d+))?", printed)
    assert m, printed
    half = 0.5 * 10.0 ** (int(m.group(2) or 0) - len(m.group(1) or ""))
    return abs(float(printed) - value) <= half * (1 + 1e-9)


def quoted(sentence: str, count: int) -> list[str]:
    """The numbers of ``sentence`` (NUM marks each; a space matches any white space)."""
    pattern = re.escape(sentence).replace(r"\ ", r"\s+").replace("NUM", NUM)
    m = re.search(pattern, TEXT)
    assert m, f"docs/model.md no longer says: {sentence!r}"
    assert len(m.groups()) == count
    _COVERED.extend(m.span(k) for k in range(1, count + 1))
    return list(m.groups())


def check(sentence: str, *values: float) -> None:
    """Each NUM of ``sentence`` as printed in the page equals the value computed here."""
    for k, (printed, value) in enumerate(zip(quoted(sentence, len(values)), values, strict=True)):
        assert agrees(printed, value), (
            f"{sentence!r}, number {k + 1}: page {printed}, model {value:.6g}"
        )


def tables() -> Iterator[list[list[tuple[str, tuple[int, int]]]]]:
    """Every table of the page: rows (separator skipped) of (cell text, span in TEXT)."""
    rows: list[list[tuple[str, tuple[int, int]]]] = []
    for line in re.finditer(r"^\|.*\|$", TEXT + "\n", re.M):
        cells = [
            (c.group(1).strip(), c.span(1))
            for c in re.finditer(r"(?<=\|)([^|]*)(?=\|)", line.group())
        ]
        cells = [(t, (line.start() + a, line.start() + b)) for t, (a, b) in cells]
        if not set(cells[0][0]) <= set("-: "):
            rows.append(cells)
        if TEXT[line.end() : line.end() + 2] != "\n|":
            yield rows
            rows = []


def table(first_header: str) -> list[list[tuple[str, tuple[int, int]]]]:
    found = [t for t in tables() if t[0][0][0] == first_header]
    assert found, f"no table headed {first_header!r} in docs/model.md"
    return [row for t in found for row in t[1:]]


def modes(den: np.ndarray) -> tuple[list[tuple[float, float]], float]:
    """(f [Hz], damping ratio) of each complex pole pair, ascending, and the real pole [Hz]."""
    roots = np.roots(den)
    pairs = sorted((abs(r) / (2 * np.pi), -r.real / abs(r)) for r in roots if r.imag > 0)
    (real,) = [abs(r) / (2 * np.pi) for r in roots if r.imag == 0]
    return pairs, real


# ---------------------------------------------------------------------- tables
def test_table_1_is_the_parameters_defaults_and_units() -> None:
    rows = table("name (code)")
    names = [row[0][0].strip("`") for row in rows]
    assert names == list(PARAM_UNITS), "Table 1 must list every SuspensionParams field, in order"
    for row in rows:
        name, (value, span), unit = row[0][0].strip("`"), row[2], row[3][0]
        assert agrees(value, getattr(P, name)), f"{name}: page {value}, model {getattr(P, name)}"
        assert unit == PARAM_UNITS[name], f"{name}: unit {unit!r}, model {PARAM_UNITS[name]!r}"
        _COVERED.append(span)


def test_wk_table_is_the_filter_and_the_standard() -> None:
    rows = table("f [Hz]")
    assert len(rows) == 9
    for (f, f_span), (computed, c_span), (iso, i_span) in rows:
        value = float(weighting.wk_magnitude(float(f)))
        assert agrees(computed, value), f"W_k({f} Hz): page {computed}, filter {value:.4f}"
        assert abs(float(iso) / value - 1) <= 0.02, f"W_k({f} Hz) off the standard's {iso}"
        _COVERED.extend((f_span, c_span, i_span))


def test_iso_classes_table() -> None:
    rows = table("class")
    assert [r[0][0] for r in rows] == list(ISO_CLASSES)
    for (cls, _), (value, span) in rows:
        assert float(value) * 1e-6 == pytest.approx(ISO_CLASSES[cls], rel=1e-12)
        _COVERED.append(span)


def constant_rows() -> Iterator[tuple[str, str, tuple[int, int]]]:
    for head in ("limit", "default"):
        for row in table(head):
            yield row[0][0].strip("`"), row[1][0], row[1][1]


@pytest.mark.parametrize(("name", "value", "span"), list(constant_rows()), ids=lambda x: str(x))
def test_constant_rows_are_the_code_constants(name: str, value: str, span: tuple[int, int]) -> None:
    module, attr = name.rsplit(".", 1)
    actual = getattr(importlib.import_module(module), attr)
    printed = [v.strip() for v in value.split(",")]
    actual_values = list(actual) if isinstance(actual, tuple) else [actual]
    assert len(printed) == len(actual_values), name
    for p, a in zip(printed, actual_values, strict=True):
        assert agrees(p, float(a)), f"{name}: page {p}, code {a}"
    _COVERED.append(span)


# ---------------------------------------------------------------------- frequency domain
def test_section_2_numbers() -> None:
    sh, c = road_spectrum("smooth-highway"), road_spectrum("C")
    pk = psd_peaks(P, sh, 20.0)
    check(
        "the Section 2 model gives RI = NUM m/s², Max G_Zsu = NUM m²/(rad/s) at NUM Hz and "
        "Max G_Zug = NUM m²/(rad/s) at NUM Hz. On ISO class C at 20 m/s it gives RI = NUM m/s²",
        float(ride_index(P, sh, 20.0)),
        float(pk["max_psd_suspension_travel"]),
        float(pk["peak_freq_suspension_travel_hz"]),
        float(pk["max_psd_tyre_deflection"]),
        float(pk["peak_freq_tyre_deflection_hz"]),
        float(ride_index(P, c, 20.0)),
    )
    (body, wheel), coil = modes(transfer_polynomials(P).den)
    check(
        "the body mode at NUM Hz (damping ratio NUM), the wheel hop at NUM Hz (damping ratio NUM) "
        "and a real coil pole at NUM Hz",
        *body,
        *wheel,
        coil,
    )
    check("unsprung mass is m_u + m_EMD (NUM kg by default)", P.unsprung_mass_passive)
    poly = transfer_polynomials(P).den
    eq9 = paper_denominator_eq9(P)
    error = float(np.max(np.abs(np.polymul(poly, [P.Li, P.R]) - eq9) / np.abs(eq9)))
    (bound,) = quoted("those of D·Q agree to a relative NUM", 1)
    assert error <= float(bound), f"Eq. 9 against D·Q: {error:.2g} > {bound}"
    assert len(poly) - 1 == 5 and len(eq9) - 1 == 6


def test_section_2b_numbers() -> None:
    sh, c = road_spectrum("smooth-highway"), road_spectrum("C")
    pk = psd_peaks(P, sh, 20.0, model="modified")
    check(
        "the modified model gives RI = NUM m/s² (Section 2: NUM m/s²), Max G_Zsu = NUM "
        "m²/(rad/s) at NUM Hz and Max G_Zug = NUM m²/(rad/s) at NUM Hz; on ISO class C at "
        "20 m/s RI = NUM m/s²",
        float(ride_index(P, sh, 20.0, model="modified")),
        float(ride_index(P, sh, 20.0)),
        float(pk["max_psd_suspension_travel"]),
        float(pk["peak_freq_suspension_travel_hz"]),
        float(pk["max_psd_tyre_deflection"]),
        float(pk["peak_freq_tyre_deflection_hz"]),
        float(ride_index(P, c, 20.0, model="modified")),
    )
    (body, wheel, emd), coil = modes(modified_polynomials(P).den)
    check(
        "the body at NUM Hz (damping ratio NUM), the wheel at NUM Hz (damping ratio NUM), the "
        "EMD mass on k_a at NUM Hz (damping ratio NUM) and the coil pole at NUM Hz",
        *body,
        *wheel,
        *emd,
        coil,
    )
    f = model_facts()
    lo, hi = (100 * x for x in f.back_emf_excess_range)
    check(
        "over NUM s (capacitor NUM F, road seeds NUM–NUM) the simulated PEMSS's RI lies NUM % "
        "above this linear model's on average (NUM % to NUM % over the seeds)",
        BACK_EMF_DURATION_S, P.c_cap, BACK_EMF_SEEDS[0], BACK_EMF_SEEDS[-1],
        100 * f.back_emf_excess, lo, hi,
    )  # fmt: skip
    assert list(BACK_EMF_SEEDS) == list(range(BACK_EMF_SEEDS[0], BACK_EMF_SEEDS[-1] + 1))


def test_quoted_facts_and_the_frequency_conventions() -> None:
    f = model_facts()
    check("the Section 2 RI over R is lowest at R = NUM Ω", f.r_best_ohm)
    sh = road_spectrum("smooth-highway")
    r, fast, ratio, slow = quoted(
        "at R = NUM Ω the RI at NUM km/h is NUM times that at NUM km/h", 4
    )
    assert agrees(r, P.R) and agrees(ratio, f.ri_speed_ratio)
    p = P.replace(R=float(r))
    recomputed = float(ride_index(p, sh, float(fast) / 3.6)) / float(
        ride_index(p, sh, float(slow) / 3.6)
    )
    assert agrees(ratio, recomputed), f"RI ratio {fast}/{slow} km/h: page {ratio}, {recomputed:.4f}"
    speeds_kmh = [3.6 * v for v in plan.plan().sweep_speeds_m_s]
    check(
        "from NUM mH up to NUM mH at any of NUM–NUM km/h",
        1e3 * plan.LI_RANGE_H[0], 1e3 * f.li_matters_above_h, min(speeds_kmh), max(speeds_kmh),
    )  # fmt: skip
    lo, hi = (float(x) for x in quoted("any C_sp > 0 and NUM ≤ N ≤ NUM", 2))
    RoadSpectrum(csp=1.0, waviness=lo)
    RoadSpectrum(csp=1.0, waviness=hi)
    for outside in (lo * (1 - 1e-9), hi * (1 + 1e-9)):
        with pytest.raises(ValueError):
            RoadSpectrum(csp=1.0, waviness=outside)
    check("smooth highway*, C_sp = NUM with N = NUM", sh.csp, sh.waviness)
    check("n0 = NUM cycles/m", ISO_N0)
    check("over NUM–NUM Hz, G_a(f)", *quadrature.RI_BAND_HZ)
    check("the largest values over NUM–NUM Hz of", *quadrature.PEAK_BAND_HZ)
    check("Simpson's rule on NUM points in ln f", quadrature._RI_POINTS)
    w = weighting
    check(
        "high pass at NUM Hz and low pass at NUM Hz (second-order Butterworth, Q = 1/√2), the "
        "acceleration–velocity transition (f3 = f4 = NUM Hz, Q4 = NUM) and the upward step "
        "(f5 = NUM Hz, Q5 = NUM, f6 = NUM Hz, Q6 = NUM) — an order-NUM filter",
        w._F1, w._F2, w._F3, w._Q4, w._F5, w._Q5, w._F6, w._Q6, len(w.wk_polynomials()[1]) - 1,
    )  # fmt: skip
    assert w._F3 == w._F4 and w._Q1 == w._Q2 == 1 / math.sqrt(2)


# ---------------------------------------------------------------------- time domain
def test_time_domain_numbers() -> None:
    check("The default step is NUM s", simulate.DEFAULT_TIME_STEP_S)
    check("L_i/R_max, which is NUM ms at the paper's values", 1e3 * P.Li / P.R_max)
    check("take half of it (not below the NUM µs floor)", 1e6 * limits.MIN_TIME_STEP_S)
    assert simulate.ACCELERATION_LAW_COIL_FRACTION == 0.5  # "take half of it"
    words = {"eight": 8}
    m = re.search(r"past (\w+) located switches", TEXT)
    assert m and words[m.group(1)] == simulate.MAX_SWITCHES_PER_STEP
    check("above NUM % the run has no converged answer", 100 * convergence.CAUTION_LIMIT)
    check("at least NUM time steps at the chosen speed", limits.MIN_STEPS_PER_FEATURE)
    check("(NUM samples per bump or sine period)", events._SAMPLES_PER_PERIOD)
    check("band NUM–NUM cycles/m", *synthesis.SYNTHESIS_BAND_CYCLES_M)
    check(
        "one period of 2^NUM samples every NUM m (a period of NUM m)",
        math.log2(synthesis.PERIOD_SAMPLES), synthesis.SYNTHESIS_DX_M, synthesis.SYNTHESIS_PERIOD_M,
    )  # fmt: skip
    check("The shortest wavelength is NUM m", synthesis.FINEST_WAVELENGTH_M)
    check(
        "elevations within ±NUM km, at most NUM rows",
        profiles.MAX_ABS_ELEVATION_M / 1e3,
        profiles.MAX_CSV_ROWS,
    )
    bump, step, sine = (events.EVENT_KINDS[k] for k in ("bump", "step", "sine"))
    check("starting at x0 (default NUM m)", bump["start"])
    check("(defaults h = NUM m, ℓ = NUM m)", bump["height"], bump["length"])
    check("z = h for x ≥ x0 (default h = NUM m", step["height"])
    check("(defaults a = NUM m, λ = NUM m)", sine["amplitude"], sine["wavelength"])
    assert all(k["start"] == bump["start"] for k in events.EVENT_KINDS.values())
    (pemss,) = [c for c in CONFIGURATIONS if c.name == "PEMSS"]
    check("R fixed (NUM Ω in the paper's comparison)", dict(pemss.changes)["R"])
    check("by default NUM s on a synthesised road", SYNTHESISED_SETTLE_S)
    s = Scenario()
    err = s.metrics(s.simulate()).energy_balance_error
    (bound,) = quoted("closes it to better than NUM of the mechanical input", 1)
    assert abs(err) < float(bound), f"energy balance error {err:.2g} ≥ {bound}"
    assert (s.controller, s.road, s.params.speed, s.duration_s, s.seed) == (
        "passive",
        "C",
        20.0,
        10.0,
        0,
    )


def test_loaded_profile_numbers() -> None:
    """§3.4's rule for a loaded profile and the measurement that chose its share (the runs are
    tests/test_road_content.py's, whose bounds the page quotes)."""
    check("still carries NUM % of its slope (elevation-rate)", 100 * content.CONTENT_SHARE)
    check("below which NUM % of that spectrum lies", 100 * content.CONTENT_SHARE)
    check("half-overlapping segments of NUM slopes", content.SEGMENT_SAMPLES)
    check("its grid would hold over NUM times its", content.MAX_GRID_FACTOR)
    check("from the synthesis's NUM m onto", synthesis.SYNTHESIS_DX_M)
    kept, edge = (float(v) for v in quoted("keeps NUM % of its slope variance at wavelengths "
                                           "from NUM times its band's shortest up", 2))  # fmt: skip
    default = simulate.DEFAULT_TIME_STEP_S
    coarsest, ratios = 0.0, []
    for kind in ("1 mm", "5 mm", "20 kHz"):
        profile = road_content.iso_csv(kind, 10.0)
        spectrum = content.slope_spectrum(profile.x, profile.elevation_m)
        assert spectrum is not None
        scale = road_content.SPEED if profile.axis == "time" else 1.0  # a period → a wavelength
        size = {s: scale / content.share_frequency(spectrum, s) for s in (0.99, kept / 100, 0.999)}
        assert size[kept / 100] >= edge * synthesis.FINEST_WAVELENGTH_M, kind
        check("At NUM % its finest wavelength is NUM m", 100 * content.CONTENT_SHARE, size[0.99])
        coarsest = max(coarsest, size[0.999])
        ratios.append(default / (size[0.999] / road_content.SPEED / limits.MIN_STEPS_PER_FEATURE))
    check("with every metric within NUM % of a run", 100 * road_content.METRIC_TOLERANCE)
    (share, dx) = quoted("A share of NUM % would take the kinks for content (its wavelength "
                         "falls below NUM m)", 2)  # fmt: skip
    assert float(share) == 99.9 and coarsest < float(dx) == synthesis.SYNTHESIS_DX_M
    check("at a step NUM–NUM times finer", min(ratios), max(ratios))
    fine = road_content.UNRESOLVED
    check(
        "with a NUM cm sine carrying NUM % of the slope variance, at NUM m/s and the default "
        "step (the sine passing in NUM steps), moves no metric by more than NUM %",
        100 * fine["wavelength_m"], 100 * fine["share"], fine["speed_m_s"],
        fine["wavelength_m"] / fine["speed_m_s"] / default, 100 * road_content.METRIC_TOLERANCE,
    )  # fmt: skip


def test_section_3c_and_4_numbers() -> None:
    check("The default f_cross = NUM Hz", P.f_cross)
    check(
        "The defaults q_tyre = NUM, q_travel = NUM and r = NUM",
        P.lqr_q_tyre,
        P.lqr_q_travel,
        P.lqr_r_force,
    )
    check("C1 counts R = NUM Ω as", P.R)
    check("C1 the PEMSS's RI is lowest near R = NUM Ω at every speed", P.R)
    alphas = sorted(c.alpha for c in CONFIGURATIONS if c.controller == "hybrid")
    least_ri, least_mst = quoted("α = NUM gives the least RI and MTD and α = NUM the least MST", 2)
    parts = quoted("C8 (least RI at α = NUM, least MTD at α = NUM, least MST at α = NUM)", 3)
    assert parts == [least_ri, least_ri, least_mst]
    source = inspect.getsource(claims_time)
    for alpha, what in ((least_ri, "RI"), (least_ri, "MTD"), (least_mst, "MST")):
        assert float(alpha) in alphas
        assert f'"{what}", "A alpha={float(alpha):.1f}"' in source, f"C8: {what} at α = {alpha}"
    check("within NUM % of the least RI", 100 * claims_frequency.RI_TOLERANCE)
    check("varies by at most NUM %", 100 * claims_frequency.LI_TOLERANCE)
    full, quick = plan.plan(), plan.plan(quick=True)
    check(
        "R NUM–NUM Ω, L_i NUM–NUM mH, NUM–NUM km/h, every α and B",
        *full.r_range_ohm, *(1e3 * x for x in full.li_range_h),
        3.6 * min(full.time_speeds_m_s), 3.6 * max(full.time_speeds_m_s),
    )  # fmt: skip
    check(
        "(R NUM–NUM Ω, L_i NUM–NUM mH)",
        full.r_values_ohm.min(), full.r_values_ohm.max(),
        1e3 * full.li_values_h.min(), 1e3 * full.li_values_h.max(),
    )  # fmt: skip
    check(
        "at NUM, NUM, NUM and NUM km/h, NUM s records after NUM s of settling, on NUM road seeds "
        "per speed (`--quick`: NUM, at a NUM ms step)",
        *(3.6 * v for v in full.time_speeds_m_s), full.duration_s, full.settle_s,
        len(full.seeds), len(quick.seeds), 1e3 * (quick.time_step_s or 0.0),
    )  # fmt: skip
    assert full.road == "C" and quick.duration_s == full.duration_s


def test_section_6_numbers() -> None:
    from app.cli.options.strategies import RECOMMENDED_SEEDS

    check("the PEMSS at the paper's R = NUM Ω; the hybrid law at α = NUM, NUM, NUM and NUM",
          inputs.PAPER_R_OHM, *inputs.HYBRID_ALPHAS)  # fmt: skip
    check(
        "log-spaced R over NUM–NUM Ω (NUM points by default, NUM at least)",
        *inputs.PASSIVE_CURVE_R_OHM, inputs.DEFAULT_PASSIVE_POINTS, inputs.MIN_PASSIVE_POINTS,
    )  # fmt: skip
    check("(NUM by default, NUM s each)", RECOMMENDED_SEEDS, inputs.DEFAULT_TABLE_DURATION_S)
    check("(hybrid at its default α = NUM)", P.alpha)
    check("the hybrid law at α = NUM ride worse", P.alpha)


@cache
def strategy_means(controller: str) -> tuple[float, float, float]:
    """Mean RI [m/s²], r.m.s. tyre deflection [mm] and ½ c_cap E² [J]: ISO C, 20 m/s, seeds
    0–9, 20 s, the paper's parameters (the page's §6 table)."""
    rows = []
    for seed in range(10):
        s = Scenario(P, controller, "C", seed, 20.0)
        m = s.metrics(s.simulate())
        rows.append((m.ride_index_m_s2, 1e3 * m.rms_tyre_deflection_m, m.energy_capacitor_j))
    ri, tyre, energy = np.mean(rows, axis=0)
    return float(ri), float(tyre), float(energy)


def test_strategy_rows_are_simulated() -> None:
    from model.timedomain.controllers import CONTROLLER_NAMES

    rows = table("strategy")
    assert [r[0][0] for r in rows] == list(CONTROLLER_NAMES)
    for (name, _), *cells in rows:
        for (printed, span), value, what in zip(
            cells, strategy_means(name), ("RI", "tyre", "E"), strict=True
        ):
            assert agrees(printed, value), f"§6 {name} {what}: page {printed}, model {value:.5g}"
            _COVERED.append(span)
    printed_vs_physical, passive_vs_physical = (
        100 * (1 - strategy_means("skyhook-physical")[0] / strategy_means(c)[0])
        for c in ("skyhook", "passive")
    )
    check(
        "the physical law's mean RI is NUM % below the printed law's and NUM % below the "
        "passive EMD's",
        printed_vs_physical,
        passive_vs_physical,
    )


# ---------------------------------------------------------------------- coverage, citations
_EXEMPT = {"2631", "8608", "2005", "2007", "2012", "127", "129", "1997"}
"""Not numbers of the model: standards, years, journal volumes."""


def test_every_number_on_the_page_is_checked() -> None:
    """Runs last (file order): the checks above record the spans of what they covered."""
    checks: list[Callable[[], None]] = [
        test_table_1_is_the_parameters_defaults_and_units,
        test_wk_table_is_the_filter_and_the_standard,
        test_iso_classes_table,
        test_section_2_numbers,
        test_section_2b_numbers,
        test_quoted_facts_and_the_frequency_conventions,
        test_time_domain_numbers,
        test_loaded_profile_numbers,
        test_section_3c_and_4_numbers,
        test_section_6_numbers,
        test_strategy_rows_are_simulated,
    ]
    for run in checks:
        run()
    for name, value, span in constant_rows():
        test_constant_rows_are_the_code_constants(name, value, span)
    headings = [m.span() for m in re.finditer(r"^#+ .*$", TEXT, re.M)]
    unchecked = []
    for m in re.finditer(r"(?<![\w.§^/−-])(\d+\.\d+(?:e-?\d+)?|\d+e-?\d+|\d{3,})(?![\w])", TEXT):
        a, b = m.span(1)
        if m.group(1) in _EXEMPT or any(h0 <= a < h1 for h0, h1 in headings):
            continue
        if not any(c0 <= a and b <= c1 for c0, c1 in _COVERED):
            line = TEXT.count("\n", 0, a) + 1
            unchecked.append(f"line {line}: {m.group(1)}")
    assert not unchecked, "numbers in docs/model.md no test checks: " + ", ".join(unchecked)


def heading_ids() -> dict[str, str]:
    """Section id (``"2b"``, ``"3 (c)"``, ``"3.8"``) → heading text."""
    out = {}
    for m in re.finditer(r"^#{2,3} (\d+[a-z]?(?:\.\d+)?(?: \([a-z]\))?)\.? (.*)$", TEXT, re.M):
        out[m.group(1)] = m.group(2)
    return out


_CITE = re.compile(
    r"docs/model\.md((?:(?:,\s*|\s+and\s+|\s*)§\s*\d+[a-z]?(?:\.\d+)?(?:\s*\([a-z]\)|\s[a-z](?!\w))?)+)"
    r'(?:,\s*"(\w+)")?'
)


_REF = re.compile(r"§\s*(\d+[a-z]?(?:\.\d+)?)(?:\s*\(([a-z])\)|\s([a-z])(?!\w))?")
"""One section of a citation: ``§2b``, ``§3 (c)``, ``§3 c``."""


def cited_files() -> list[Path]:
    folders = ("app", "model", "tests", "benchmarks", "scripts", "docs")
    found = [p for f in folders for p in sorted((REPO / f).rglob("*")) if p.is_file()]
    return [REPO / "README.md", *(p for p in found if p.suffix in (".py", ".md"))]


def citations() -> Iterator[tuple[str, str, str | None]]:
    """(file, section id, a word its section's sub-heading must name) of every citation."""
    for path in cited_files():
        text = re.sub(r"\s+", " ", path.read_text(encoding="utf-8"))
        for m in _CITE.finditer(text):
            for ref in _REF.finditer(m.group(1)):
                sub = ref.group(2) or ref.group(3)
                section = f"{ref.group(1)} ({sub})" if sub else ref.group(1)
                yield str(path.relative_to(REPO)), section, m.group(2)


def test_every_cited_section_exists() -> None:
    ids = heading_ids()
    found = list(citations())
    assert len(found) > 50, "the citation pattern no longer finds the code's citations"
    assert {"1", "2", "2b", "3", "3 (c)", "3c", "4", "5", "6"} <= {s for _, s, _ in found}
    missing = sorted({f"{f}: §{s}" for f, s, _ in found if s not in ids})
    assert not missing, f"sections cited but not in docs/model.md: {missing}"
    for f, section, word in found:
        if word:
            subs = [
                t
                for k, t in ids.items()
                if k.startswith(section + ".") or k.startswith(section + " (")
            ]
            assert any(word.lower() in t.lower() for t in subs), f"{f}: §{section} has no {word!r}"


def test_no_citation_of_the_unshipped_spec() -> None:
    for folder in ("app", "model"):
        for path in (REPO / folder).rglob("*.py"):
            assert "MODEL.md" not in path.read_text(encoding="utf-8"), path
