"""Unstable intervals of a speed sweep by a scan and root finding, for any model whose
multipliers come one speed at a time (shooting, perturbed runs): the models hand in their
own ``excess(nu)`` (spectral radius - 1 - tolerance), this module knows no model."""

from __future__ import annotations

import numpy as np


def unstable_intervals(excess, nus, xtol: float = 1e-7) -> list[tuple]:
    """``(lo, hi, open_lo, open_hi)`` of every run of ``excess(nu) > 0`` over the scan
    ``nus``, each inner edge refined by Brent's method to ``xtol`` in nu; ``open_*``: the run
    reaches that end of the scan. Intervals narrower than the scan step may be missed."""
    from scipy.optimize import brentq

    nus = np.asarray(nus, dtype=float)
    bad = np.array([excess(float(nu)) > 0 for nu in nus])
    out, i = [], 0
    while i < len(nus):
        if not bad[i]:
            i += 1
            continue
        j = i
        while j + 1 < len(nus) and bad[j + 1]:
            j += 1
        lo = nus[0] if i == 0 else brentq(excess, nus[i - 1], nus[i], xtol=xtol)
        hi = nus[-1] if j == len(nus) - 1 else brentq(excess, nus[j], nus[j + 1], xtol=xtol)
        out.append((float(lo), float(hi), i == 0, j == len(nus) - 1))
        i = j + 1
    return out
