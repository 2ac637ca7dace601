"""Driveline check 3: the torsional natural frequencies of the lumped chain against the
continuous shafts' (a transfer-matrix frequency equation), converging in the elements a
shaft; how far the one-element machine of the cross-family checks is from the real one."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from comparisons import verdicts as V
from comparisons.check import CheckResult, check
from comparisons.figures import finish
from comparisons.tolerances import tolerance
from ujoint import models
from ujoint.driveline_case import Driveline
from ujoint.models import DRIVELINE, TORSION

from . import common

TOL = tolerance("driveline-frequencies", "lumped chain against the continuous shafts")
SEGMENTS = (1, 4, 16, 64)


def frequency_function(case: Driveline):
    """``f(omega)`` whose positive roots are the undamped torsional frequencies (rad/s) of the
    driveline with straight joints and continuous shafts: the state (angle, torque) carried
    from the source by transfer matrices (a uniform shaft: ``[[cos kl, sin kl / (GJ k)],
    [-GJ k sin kl, cos kl]]``, ``k = omega sqrt(rho / G)``; a coupling: the angle jumps by
    T / k_c; an inertia: the torque drops by J omega^2 theta), ``f`` the free end's torque
    after the load's inertia, or the end's angle for a constant-speed load. A prescribed
    source starts the state at (0, 1); a torque-driven one is a free end with its inertia,
    (1, -J_s omega^2). A straight Hooke
    joint is a rigid connection (its speed ratio is 1 on average and exactly at zero angle)."""
    d, load = case.driver, case.load

    def f(omega):
        w2 = omega * omega
        theta, torque = (1.0, -d.source_inertia * w2) if d.torque_driven else (0.0, 1.0)
        if d.elastic:
            theta += torque / d.stiffness
            torque -= d.inertia * w2 * theta
        for s in case.shafts:
            GJ = s.torsional_spring * s.length
            rhoJ = s.polar_inertia / s.length
            k = omega * math.sqrt(rhoJ / GJ)
            c, sn = math.cos(k * s.length), math.sin(k * s.length)
            theta, torque = (c * theta + (sn / (GJ * k) if k > 0 else s.length / GJ) * torque,
                             -GJ * k * sn * theta + c * torque)
        if load.kind == "constant-speed":
            return theta
        return torque - load.inertia * w2 * theta

    return f


def continuous_frequencies(case: Driveline, omega_max: float, n_scan: int = 20000) -> np.ndarray:
    """The roots of :func:`frequency_function` in (0, omega_max] (rad/s): a scan of
    ``n_scan`` points, each sign change refined by Brent's method to 1e-12 relative."""
    from scipy.optimize import brentq

    f = frequency_function(case)
    w = np.linspace(omega_max * 1e-6, omega_max, n_scan)
    v = np.array([f(x) for x in w])
    roots = [brentq(f, w[i], w[i + 1], xtol=1e-12 * w[i + 1])
             for i in range(len(w) - 1) if v[i] == 0.0 or v[i] * v[i + 1] < 0.0]
    return np.array(roots)


@check("driveline-frequencies", applies=common.applies, machine=DRIVELINE)
def frequencies(case: Driveline, out: Path, quick: bool, thorough: bool = False) -> CheckResult:
    """The at-rest torsional frequencies of the lumped chain (``driveline-torsion``'s, the
    machine every family builds) at 1, 4, 16 and 64 elements a shaft against the continuous
    shafts' (:func:`continuous_frequencies`, the transfer-matrix frequency equation, straight
    joints, undamped), for every mode below 3 nu_max (at least two): at 64 elements within
    1e-3; beside: the order of convergence from 16 to 64 elements (second order expected:
    half of each element's inertia at each of its nodes; moving a massless output yoke's
    half-element to the next node is O(h) of an O(h) inertia) and the one-element machine's
    error, which the cross-family checks share (like with like) and do not correct."""
    from reduced_models.frequencies import natural_frequencies

    omega0 = case.omega0
    nu_stop = max(common.SPEED_MARGIN * case.nu_max, 1.0)
    lumped = {m: np.asarray(natural_frequencies(models.make(TORSION, case, segments=m)).nu_n)
              for m in SEGMENTS}
    wanted = max(2, int(np.sum(lumped[SEGMENTS[-1]] <= nu_stop)))
    omega_max = 1.2 * omega0 * float(lumped[SEGMENTS[-1]][min(wanted, len(lumped[SEGMENTS[-1]])) - 1])
    cont = continuous_frequencies(case, omega_max) / omega0
    if len(cont) < wanted:
        omega_max *= 2.0
        cont = continuous_frequencies(case, omega_max) / omega0
    cont = cont[:wanted]
    verdicts, rows = [], []
    for r, ref in enumerate(cont):
        errs = {m: (float(lumped[m][r] / ref - 1.0) if len(lumped[m]) > r else None)
                for m in SEGMENTS}
        fine, mid = errs[SEGMENTS[-1]], errs[SEGMENTS[-2]]
        order = (math.log(abs(mid / fine)) / math.log(SEGMENTS[-1] / SEGMENTS[-2])
                 if fine and mid else float("nan"))
        verdicts.append(V.rel(f"mode {r + 1}, {SEGMENTS[-1]} elements a shaft vs the continuous "
                              "shafts", float(lumped[SEGMENTS[-1]][r]), float(ref), TOL,
                              "the transfer-matrix root"))
        verdicts.append(V.at_least(f"mode {r + 1}, the order of convergence ({SEGMENTS[-2]} to "
                                   f"{SEGMENTS[-1]} elements)", order, 1.5, beside=True))
        rows.append({"mode": r + 1, "continuous_nu": float(ref), "rpm": float(case.rpm(ref)),
                     "relative_error_by_segments": errs, "order": order})
    one = [row["relative_error_by_segments"][1] for row in rows]
    res = CheckResult(
        name="driveline-frequencies", case=case.name,
        models=[f"{TORSION} (lumped chain)", "continuous shafts (transfer matrices)"],
        metrics={"modes": rows}, tolerance=f"{100 * TOL:g} % at {SEGMENTS[-1]} elements",
        verdicts=verdicts, details={"segments": list(SEGMENTS), "one_element_error": one},
        summary=("torsional modes " + ", ".join(f"{row['rpm']:.0f}" for row in rows)
                 + f" rpm (continuous shafts); the chain at {SEGMENTS[-1]} elements within "
                 + ", ".join(f"{abs(row['relative_error_by_segments'][SEGMENTS[-1]]):.1e}"
                             for row in rows)
                 + "; the one-element machine of the cross-family checks off by "
                 + ", ".join(f"{e:+.1e}" for e in one if e is not None)))
    from ujoint.plotting import _axes

    ax = _axes(None, figsize=(8.0, 3.8))
    for row in rows:
        e = row["relative_error_by_segments"]
        ms = [m for m in SEGMENTS if e[m] is not None]
        ax.loglog(ms, [abs(e[m]) for m in ms], "o-", label=f"mode {row['mode']} "
                  f"({row['rpm']:.0f} rpm)")
    ax.loglog(SEGMENTS, [0.05 / m ** 2 for m in SEGMENTS], "k:", lw=0.8, label="second order")
    ax.axhline(TOL, color="C3", lw=0.8, ls="--", label=f"tolerance {TOL:g}")
    ax.set_xlabel("elements a shaft")
    ax.set_ylabel("|lumped / continuous - 1|")
    ax.set_title(f"{case.name}: torsional frequencies against the continuous shafts", fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    ax.grid(alpha=0.3, which="both")
    finish(ax, res, out, "driveline-frequencies")
    return res
