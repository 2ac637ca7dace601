"""Unstable intervals of a speed sweep by a scan and root finding, for any model whose
multipliers come one speed at a time (shooting, perturbed runs): the models hand in their
own ``excess(nu)`` (spectral radius - 1 - tolerance), this module knows no model."""

from __future__ import annotations

import math

import numpy as np

from .errors import SolverError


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


def _pair_nearest_minus_one(mu):
    """The two multipliers nearest -1 in angle (a principal zone's pair)."""
    mu = np.asarray(mu, dtype=complex)
    order = np.argsort(np.abs(mu / np.maximum(np.abs(mu), 1e-300) + 1.0))
    return mu[order[0]], mu[order[1]]


def _pair_at_minus_one(mu) -> float:
    """F of the multiplier pair nearest -1 (the pair of a principal zone: its mode
    turns half a cycle a period): ``F = (pi - theta)^2`` while the pair sits on a circle at
    angles +-theta, ``F = -sigma^2`` once it has split along the negative real axis into
    ``-r e^(+-sigma)``. At a Krein collision both vanish like the distance to the edge with
    the same constant, so F is smooth through the edge and a root finder converges on it in a
    few steps (the spectral radius, flat outside and a square root inside, would not)."""
    a, b = _pair_nearest_minus_one(mu)
    if a.real < 0 and b.real < 0 and abs(a.imag) < 1e-12 * abs(a) and abs(b.imag) < 1e-12 * abs(b):
        sigma = 0.5 * abs(math.log(abs(a)) - math.log(abs(b)))
        return -sigma * sigma
    theta = 0.5 * (abs(np.angle(a)) + abs(np.angle(b)))
    return (math.pi - theta) ** 2


def principal_zone(multipliers, center: float, half: float, xtol: float,
                   tolerance: float, widen: int = 3) -> dict:
    """The principal zone near ``center`` (nu) of a model whose multipliers over the period
    pi / Omega come one speed at a time (``multipliers(nu)`` -> array): the two edges where
    the pair nearest -1 collides there (Brent's method on :func:`_pair_at_minus_one`'s F to
    ``xtol``), bracketed by ``center +- half`` (widened up to ``widen`` times by 4 when an
    end is inside the zone) and the radius of that pair at the zone's middle (the zone's own
    growth, not the largest of all multipliers: in a damped chain a lightly damped other
    mode can be larger). Returns ``{"lo",
    "hi", "middle", "radius" (at the middle), "growth_per_revolution", "unstable" (the radius
    past 1 + ``tolerance``), "evaluations", "found"}``; ``found`` False (no edges; "radius"
    and "nearest": at the pair's nearest approach to -1) when the pair does not split (a
    zone closed by damping, or none there). With damping the edges are those of the
    frequency lock, the instability lies inside them where the radius passes 1 +
    ``tolerance``."""
    from scipy.optimize import brentq

    count = [0]
    memo = {}

    def at(nu):
        if nu not in memo:
            count[0] += 1
            memo[nu] = np.asarray(multipliers(float(nu)), dtype=complex)
        return memo[nu]

    def F(nu):
        return _pair_at_minus_one(at(nu))

    lo, hi = center - half, center + half
    for _ in range(widen + 1):
        if F(lo) > 0 and F(hi) > 0:
            break
        half *= 4.0
        lo, hi = center - half, center + half
    else:
        raise SolverError(f"principal zone near nu = {center:.6g}: the bracket +-{half:.3g} "
                           "still ends inside the zone")
    mid = center
    if F(mid) >= 0:
        # the middle may miss a narrow zone placed off the estimate: the least F on a
        # scan of the bracket is the nearest approach of the pair to -1
        nus = np.linspace(lo, hi, 17)[1:-1]
        vals = [F(nu) for nu in nus]
        mid = float(nus[int(np.argmin(vals))])
    def radius_of(nu):  # the zone's own pair: in a damped chain another mode may be larger
        return float(max(abs(x) for x in _pair_nearest_minus_one(at(nu))))

    if F(mid) >= 0:
        return {"found": False, "lo": None, "hi": None, "middle": None,
                "radius": radius_of(mid), "growth_per_revolution": None,
                "evaluations": count[0], "nearest": mid}
    e_lo = brentq(F, lo, mid, xtol=xtol)
    e_hi = brentq(F, mid, hi, xtol=xtol)
    m = 0.5 * (e_lo + e_hi)
    radius = radius_of(m)
    return {"found": True, "lo": float(e_lo), "hi": float(e_hi), "middle": float(m),
            "radius": radius, "growth_per_revolution": 2.0 * math.log(radius),
            "unstable": radius > 1.0 + tolerance, "evaluations": count[0]}
