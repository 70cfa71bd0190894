"""The linear signal rows the acceleration-driven laws read: z̈_s = g·x."""

from __future__ import annotations

from model.params import SuspensionParams

__all__ = ["body_acceleration_row", "limits"]


def limits(params: SuspensionParams) -> tuple[float, float]:
    """(R_min, R_max) [Ω], the clips every switching law shares."""
    return params.R_min, params.R_max


def body_acceleration_row(params: SuspensionParams) -> tuple[float, ...]:
    """Coefficients g with z̈_s = g·x, x = (z_s, z_EMD, z_u, ż_s, ż_EMD, ż_u, i, E, z_g).

    From Eq. 12 and the EMD force f = −Φ i − c_e ż_sE − I_e z̈_sE solved with the 2×2 mass
    matrix (docs/model.md §3): z̈_s = [(m_EMD + I_e) f_s + I_e f_E]/det, f_s = −k_s (z_s − z_u)
    − Φ i − c_e ż_sE, f_E = −k_a (z_EMD − z_u) + Φ i + c_e ż_sE [1/s², 1/s, m/(s² A)].
    """
    p = params
    det = p.ms * p.m_emd + p.Ie * (p.ms + p.m_emd)
    a_s, a_e = (p.m_emd + p.Ie) / det, p.Ie / det
    rel = a_s - a_e  # the weight of the EMD force, which acts on f_s and −f_E
    return (-a_s * p.ks, -a_e * p.ka, a_s * p.ks + a_e * p.ka, -rel * p.ce, rel * p.ce, 0.0,
            -rel * p.phi, 0.0, 0.0)  # fmt: skip
