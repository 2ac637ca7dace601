"""The paper's stability conclusions redone with the consistent span torque (docs/torque.md).

Called by :func:`comparisons.reproduce.run` for any case. Side by side, ``paper`` (eqs 23-24
and 31 as printed, follower load) and ``consistent`` (each load type):

* the flutter boundary Gamma_f(nu) of every mode pair (eqs 35-37; pair 0 the bearing modes,
  pair j the j-th bending pair), over the case's speed range, without and with shaft material
  damping, and the lowest Gamma_f of each pair against the material damping ratio 0..1 %;
* the first bending pair's torque threshold from the Floquet multipliers (the periodic system,
  joint angles included), at two low speeds;
* the case's parametric chart (Figs 6 / 12 for the paper's cases) in both forms, flutter
  regions included.

Everything here is derived from the case (its speed range nu_max, its torque range
gamma_max); nothing is specific to the paper's two machines.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from reduced_models import FlexibleLinear
from reduced_models.flutter import (
    flutter_speeds,
    follower_flutter_limit,
    pair_flutter_boundary,
    pair_flutter_gamma,
)
from reduced_models.multipliers import multipliers
from reduced_models.plotting import save
from reduced_models.stability import chart
from ujoint.cases import LOAD_TYPES, Case

TERMS = 4  # bearing pair and three bending pairs
# the sensitivity every report shows (0, 0.1 %, 0.5 %), and 1 %
MATERIAL_DAMPING = (0.0, 0.001, 0.005, 0.01)
CONVERGENCE_TERMS = (2, 4, 6, 8, 12)  # the undamped onset against the number of terms
# fractions of the first bending critical speed at which the first pair's threshold with
# material damping is followed up to the critical speed (it keeps falling there)
NEAR_CRITICAL = (0.3, 0.5, 0.7, 0.8, 0.9, 0.95, 0.98, 0.99, 0.995, 0.999)


def _variants(case: Case):
    out = {"paper": case.replace(torque_form="paper", load="follower")}
    for load in LOAD_TYPES:
        out[f"consistent {load}"] = case.replace(torque_form="consistent", load=load)
    return out


def _speeds(case: Case):
    return flutter_speeds(case, 12)


def pair_boundaries(case: Case):
    """Gamma_f per pair for every variant, with zeta_m = 0 and 0.5 %, and the thresholds
    (lowest Gamma_f over the speed range) against zeta_m."""
    nus = _speeds(case)
    res = {"nu": nus.tolist(), "terms": TERMS, "variants": {}}
    for name, c in _variants(case).items():
        entry = {}
        for zm in MATERIAL_DAMPING:
            r = pair_flutter_boundary(FlexibleLinear(c.replace(material_damping_ratio=zm), TERMS),
                                      nus, gamma_max=1.0)
            # below the first bending critical speed: above it material damping alone
            # destabilizes the pair (Jeffcott), at zero torque
            sub = nus < r.pair_nu_n[1, 0] if len(r.pair_nu_n) > 1 else np.ones(len(nus), bool)
            low = np.min(r.gamma_f[sub], axis=0)
            entry[f"{zm:g}"] = {"gamma_f": r.to_dict()["gamma_f"],
                                "threshold": [None if not np.isfinite(g) else float(g)
                                              for g in low],
                                "supercritical_unstable_without_torque":
                                    bool(np.any(r.gamma_f[~sub] <= 1e-8)),
                                "pair_nu_n": r.pair_nu_n.tolist()}
        res["variants"][name] = entry
    return res


def _pair_growth(case, nu, gamma, pair):
    return multipliers(FlexibleLinear(case, 2), nu, gamma, liouville_tol=None).of_pair(pair)


def floquet_threshold(case: Case, nu: float, pair: int = 1, gamma_hi: float = 0.01):
    """Smallest Gamma at which the pair's Floquet growth turns positive (bisection, 1e-3
    relative; N = 2 terms: the bearing and the first bending pair). None if stable up to
    gamma_hi."""
    if _pair_growth(case, nu, gamma_hi, pair) <= 0:
        return None
    lo, hi = 0.0, gamma_hi
    while hi - lo > 1e-3 * hi:
        mid = 0.5 * (lo + hi)
        if _pair_growth(case, nu, mid, pair) > 0:
            hi = mid
        else:
            lo = mid
    return hi


def thresholds(case: Case):
    out = {}
    for name, c in _variants(case).items():
        out[name] = {}
        for nu in (0.003, 0.02):
            if nu > case.nu_max:
                continue
            out[name][f"nu={nu:g}"] = {
                "case joint": floquet_threshold(c, nu),
                "straight joint": floquet_threshold(c.replace(alpha0=0.0, delta0=0.0), nu)}
    return out


def charts(case: Case, out: Path):
    """The case's low-speed chart (its bearing modes' zones) in both forms, N = 2."""
    from reduced_models.frequencies import natural_frequencies

    nu2 = natural_frequencies(FlexibleLinear(case, 2)).nu_n[1]
    nus = np.linspace(0.2 * nu2, min(1.25 * nu2, case.nu_max), 120)
    gammas = np.linspace(0.0, case.gamma_max * 0.6, 48)
    res = {}
    for name in ("paper", "consistent follower"):
        c = _variants(case)[name]
        ch = chart(FlexibleLinear(c, 2), nus, gammas)
        ax = ch.plot()
        ax.set_title(f"{case.name}, flexible N = 2, {name} torque", fontsize=9)
        stem = "chart_" + name.replace(" ", "_")
        save(ax, out / f"{stem}.png")
        ch.save(out / f"{stem}.npz")
        first = ch.gamma[ch.unstable.all(axis=1)]
        res[name] = {"figure": f"{stem}.png", "unstable_fraction": float(ch.unstable.mean()),
                     "lowest_gamma_unstable_at_every_speed":
                         float(first.min()) if first.size else None,
                     "liouville_max": ch.liouville_max}
    return res


def onset_convergence(case: Case):
    """The consistent follower model without material damping: the flutter onset (lowest
    threshold of any pair over the case's speeds below the first bending critical speed)
    for N = 2..12 terms, the pair that sets it, and the closed-form limit as the pairs grow
    (:func:`reduced_models.flutter.follower_flutter_limit`)."""
    c = case.replace(torque_form="consistent", load="follower", material_damping_ratio=0.0)
    nus = _speeds(case)
    rows = []
    for n in CONVERGENCE_TERMS:
        r = pair_flutter_boundary(FlexibleLinear(c, n), nus, gamma_max=1.0)
        sub = nus < r.pair_nu_n[1, 0] if len(r.pair_nu_n) > 1 else np.ones(len(nus), bool)
        t = np.min(r.gamma_f[sub], axis=0)
        p = int(np.argmin(t))
        rows.append({"terms": n, "onset": float(t[p]), "pair": p, "pairs": len(t),
                     "thresholds": [float(x) if np.isfinite(x) else None for x in t]})
    return {"rows": rows, "limit": follower_flutter_limit(c)}


def near_critical(case: Case, zeta_m: float = 0.005):
    """The first bending pair's flutter threshold with material damping ``zeta_m`` as the
    speed approaches the first bending critical speed from below (N = TERMS): rotating
    damping stabilizes less and less as the spin approaches the whirl."""
    c = case.replace(torque_form="consistent", load="follower", material_damping_ratio=zeta_m)
    m = FlexibleLinear(c, TERMS)
    from reduced_models.frequencies import natural_frequencies

    crit = float(natural_frequencies(m).nu_n[2])
    rows = [{"fraction": f, "nu": f * crit,
             "gamma_f": float(pair_flutter_gamma(m, f * crit, gamma_max=1.0)[1])}
            for f in NEAR_CRITICAL]
    return {"zeta_m": zeta_m, "critical_nu": crit, "rows": rows}


def run(case: Case, out: Path):
    return {"pair_flutter": pair_boundaries(case), "onset_convergence": onset_convergence(case),
            "near_critical": near_critical(case), "floquet_threshold": thresholds(case),
            "charts": charts(case, out)}


def _g(x):
    return "none" if x is None else f"{x:.3g}"


def render(t: dict, gamma_max: float) -> list[str]:
    """Markdown lines; ``gamma_max``: the case's practical torque limit (the box)."""
    pf = t["pair_flutter"]
    L = ["## The torque-loaded flexible shaft: consistent sign against the paper form", "",
         "docs/torque.md derives the span torque's sign. Lowest flutter torque Gamma_f over "
         f"nu = {pf['nu'][0]:.3g}..{pf['nu'][-1]:.3g} below the first bending critical speed "
         f"(eqs 35-37, N = {pf['terms']}), per mode pair; the case's practical torque limit is "
         f"Gamma = {gamma_max:g}. 'none': no flutter up to Gamma = 1.", ""]
    some = next(iter(pf["variants"].values()))["0"]["pair_nu_n"]
    head = ["bearing"] + [f"bending {j}" for j in range(1, len(some))]
    L += ["| form, load | zeta_m | " + " | ".join(
              f"{h} ({a:.3f}/{b:.3f})" for h, (a, b) in zip(head, some)) + " |",
          "|---|---|" + "---|" * len(head)]
    for name, entry in pf["variants"].items():
        for zm, e in entry.items():
            cells = [_g(x) + (" **in box**" if x is not None and x <= gamma_max else "")
                     for x in e["threshold"]]
            note = " (above the critical speed: unstable at zero torque)" if e[
                "supercritical_unstable_without_torque"] else ""
            L.append(f"| {name} | {100 * float(zm):g} %{note} | " + " | ".join(cells) + " |")
    oc = t["onset_convergence"]
    L += ["", "Onset without material damping against the number of Galerkin terms N (each pair's "
          "own threshold is converged in N; the onset is set by the highest pair kept and "
          f"tends to the closed-form limit Gamma = {_g(oc['limit'])} as the pairs grow, "
          "docs/flutter.md):", "", "| N | onset | set by pair | against the limit |",
          "|---|---|---|---|"]
    for row in oc["rows"]:
        L.append(f"| {row['terms']} | {_g(row['onset'])} | {row['pair']} of {row['pairs'] - 1} | "
                 f"{100 * (row['onset'] / oc['limit'] - 1):+.1f} % |")
    nc = t["near_critical"]
    L += ["", f"First bending pair with material damping {100 * nc['zeta_m']:g} %, towards the "
          f"first bending critical speed nu = {nc['critical_nu']:.4g}:", "",
          "| nu / critical | nu | Gamma_f |", "|---|---|---|"]
    L += [f"| {r['fraction']:g} | {r['nu']:.4g} | {_g(r['gamma_f'])} |" for r in nc["rows"]]
    L += ["", "First bending pair, Floquet threshold (Gamma at which its multiplier leaves the "
          "unit circle, N = 2):", "", "| form, load | speed | case joint | straight joint |",
          "|---|---|---|---|"]
    for name, rows in t["floquet_threshold"].items():
        for speed, v in rows.items():
            L.append(f"| {name} | {speed} | {_g(v['case joint'])} | {_g(v['straight joint'])} |")
    L.append("")
    for name, c in t["charts"].items():
        L += [f"Chart, {name}: unstable fraction {c['unstable_fraction']:.3f}, unstable at every "
              f"speed from Gamma = {_g(c['lowest_gamma_unstable_at_every_speed'])}", "",
              f"![{name}]({c['figure']})", ""]
    return L
