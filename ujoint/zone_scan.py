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


def scan_zones(model, gamma: float, nu_lo: float, nu_hi: float, n_scan: int, xtol: float,
               multipliers, label, tolerance: float):
    """The :class:`ujoint.results.ZonesResult` of ``model`` over [nu_lo, nu_hi] at ``gamma``:
    ``multipliers(nu)`` gives a :class:`ujoint.results.MultiplierResult`, a speed counts as
    unstable where its spectral radius passes 1 + ``tolerance``, and each interval is named
    by ``label(multipliers at its centre)``."""
    from .cases import check_nu
    from .errors import InputError
    from .results import ZonesResult
    from .rows import ZoneInterval

    check_nu([nu_lo, nu_hi], "nu range")
    if not nu_lo < nu_hi:
        raise InputError(f"nu range must satisfy A < B, got {nu_lo!r}:{nu_hi!r}")
    if not (isinstance(n_scan, (int, np.integer)) and n_scan >= 3):
        raise InputError(f"n_scan must be an integer >= 3, got {n_scan!r}")

    def excess(nu):
        return multipliers(nu).spectral_radius - 1.0 - tolerance

    intervals = []
    for lo, hi, open_lo, open_hi in unstable_intervals(excess, np.linspace(nu_lo, nu_hi, n_scan),
                                                       xtol):
        c = multipliers(0.5 * (lo + hi))
        intervals.append(ZoneInterval(
            nu_lo=lo, nu_hi=hi, open_lo=open_lo, open_hi=open_hi,
            width_rpm=float(model.case.rpm(hi - lo)), label=label(c),
            growth_per_revolution=float(c.growth_per_revolution[0])))
    return ZonesResult(case=model.case.name, model=model.name, gamma=float(gamma),
                       nu_range=(float(nu_lo), float(nu_hi)),
                       scan_step=float((nu_hi - nu_lo) / (n_scan - 1)), intervals=intervals)
