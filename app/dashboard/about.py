"""Text of the dashboard's "About the model" tab (markdown): equations, sliders, resolved notes."""

from __future__ import annotations

__all__ = ["ABOUT_MARKDOWN", "about_markdown"]

ABOUT_MARKDOWN = """
### The model

A quarter car: body m_s on the suspension spring k_s and the electromagnetic damper (EMD), wheel
m_u on the tyre k_t. The EMD is a DC motor turned by a ball screw: its force is

```
f = −Φ i − c_e ż_su − I_e z̈_su                      (Eq. 2, 3)
L_i di/dt + R i = Φ ż_su                             (Eq. 4)
```

so that electrically it damps with about c = Φ²/R: **a larger R gives less damping**.

**Passive EMD suspension (PEMSS), frequency domain** (paper Section 2; EMD mass on the wheel):

```
m_s z̈_s =  −k_s z_su + f
m_u z̈_u =   k_s z_su − f − k_t (z_u − z_g)            (Eq. 1)
F(s)   = −[Φ² s/(R + L_i s) + c_e s + I_e s²] Z_su   (Eq. 5)
```

H1 = body acceleration / z_g, H2 = suspension travel / z_g, H3 = tyre deflection / z_g are
re-derived from these equations (order 5). Output PSDs are G = |H(jω)|² G_zg(ω) (Eq. 10) with
the ISO 8608 road G_zg(ω) = C_sp/(2πv) · ((ω/2π)/v)^(−N) (Eq. 11). The ride index RI is the
ISO 2631-1 W_k-weighted r.m.s. body acceleration over 0.5–80 Hz.

**Semi-active modified suspension (SAEMSS), time domain** (Section 3): a spring k_a in series
under the EMD, with the EMD mass m_EMD between them (Eq. 12). The circuit charges a capacitor
c_cap through a rectifier:

```
regeneration, Φ|ż_sE| ≥ E:  L_i di/dt = Φ ż_sE − R i − E sgn(ż_sE),  dE/dt = i sgn(ż_sE)/c_cap
dissipation,  Φ|ż_sE| < E:  L_i di/dt = Φ ż_sE − R i,               dE/dt = 0   (Eq. 13–16)
```

Controllers set R(t): **PEMSS** fixed R; **SAEMSS-A on-off hybrid** R = α R_s + (1 − α) R_g,
skyhook part R_s = R_min if ż_s ż_su ≥ 0 else R_max, groundhook part R_g = R_min if
−ż_u ż_su ≥ 0 else R_max (Eq. 17–18); **SAEMSS-B continuous skyhook** R = clip(R_c ż_s/ż_su,
R_min, R_max) if ż_s ż_su ≥ 0 else R_max (Eq. 19).

### What each slider does

| control | physical meaning | what to watch |
|---|---|---|
| R [Ω] | circuit resistance of the passive EMD; damping ≈ Φ²/R | RI is lowest near 5.5 Ω; low R locks the wheel to the body |
| L_i [mH] | coil inductance; electrical time constant L_i/R | almost no effect until tens of mH |
| k_a [kN/m] | spring in series with the EMD (time domain) | softer k_a isolates the EMD from harshness, lowers harvest |
| α [–] | skyhook share of the on-off hybrid law (1 = pure skyhook, 0 = groundhook) | SAEMSS-A only |
| R_c [Ω] | gain of the continuous skyhook law, R_min < R_c < R_max | SAEMSS-B only |
| speed [km/h] | vehicle speed; the road PSD scales with v^(N−1) | RI, travel and tyre deflection grow with speed |

### Where the paper is ambiguous, and what this model does

- Eq. 4 prints the motor constant as "d": it is Φ.
- The numerators of Eq. 6–8 are garbled; H1–H3 are derived from Eq. 1–5. The paper's 6th-order
  denominator (Eq. 9) equals the minimal 5th-order one times (L_i s + R), a cancelled factor.
- In Section 2 the EMD mass (10 kg) is added to the wheel; in Section 3 it is its own body.
- The paper writes dE/dt = i/c_cap; with the rectifier the capacitor current is i·sgn(ż_sE),
  otherwise it would discharge on every rebound stroke. The rectifier also blocks reverse
  current: a current still flowing against sgn(ż_sE) passes through R only (dissipation mode).
- In the control laws ż_su = ż_s − ż_u as printed, even in the modified model.
- The paper's measured road (Fig. 12) is not published: ISO 8608 synthesised roads (random
  phases from a seed, 0.011–2.83 cycles/m) or an uploaded CSV stand in for it.
- "Max of G_Zsu / G_Zug" are peak values over frequency of the PSDs of Eq. 10, per rad/s.
- The time simulation starts at rest with E = 0 and the road shifted so that z_g(0) = 0.
"""


def about_markdown() -> str:
    """The About tab's text (markdown)."""
    return ABOUT_MARKDOWN
