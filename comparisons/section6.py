"""Section 6 of the paper by the monodromy matrix: zones, widths, damping, charts.

Called by :func:`comparisons.reproduce.run`; every number of the README's section 6 tables
comes from here.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.optimize import brentq

from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.flutter import flutter_gamma
from reduced_models.plotting import save
from reduced_models.stability import chart, floquet
from reduced_models.stability import zones as _unnamed_zones
from ujoint.cases import Case
from ujoint.models import FLEXIBLE

from . import paper


def zones(model, *args, **kw):
    """``reduced_models.stability.zones`` with the paper's zone names on the intervals."""
    z = _unnamed_zones(model, *args, **kw)
    z.intervals = paper.name_zones(model.case, z.intervals)
    return z


def _zone_rows(z):
    return [{k: iv[k] for k in ("label", "paper_name", "kind", "nu_lo", "nu_hi", "width_rpm")}
            for iv in z.intervals]


def _by_name(z):
    return {iv["paper_name"]: iv for iv in z.intervals if iv["paper_name"]}


def _chart(model, out: Path, name, nu, gamma, title_extra=""):
    ch = paper.name_chart(model.case, chart(model, np.linspace(*nu), np.linspace(*gamma)))
    ax = ch.plot()
    if title_extra:
        ax.set_title(ax.get_title() + title_extra, fontsize=9)
    save(ax, out / f"{name}.png")
    ch.save(out / f"{name}.npz")
    return {"figure": f"{name}.png", "error_estimate": ch.error_estimate,
            "liouville_max": ch.liouville_max, "unstable_fraction": float(ch.unstable.mean()),
            "min_unstable_gamma": float(ch.gamma[ch.unstable.any(axis=1)].min())
            if ch.unstable.any() else None}


def flutter_vs_monodromy(model, nus):
    """Gamma_f from eqs 35-37 against the monodromy boundary (rho = 1) at each nu."""
    rows = []
    for nu in nus:
        gf = flutter_gamma(model, nu)
        f = lambda g: floquet(model, nu, g, n_check=0).spectral_radius[0] - 1.0
        try:
            gm = brentq(f, 0.7 * gf, 1.3 * gf, xtol=1e-12)
        except ValueError:
            gm = float("nan")  # a parametric zone overlaps the boundary here
        rows.append({"nu": float(nu), "gamma_f_section5": gf, "gamma_f_monodromy": gm,
                     "relative_difference": (gm - gf) / gf})
    return rows


def laboratory(case: Case, out: Path):
    res = {}
    rigid, flex = RigidLinear(case), FlexibleLinear(case, 3)
    zr = zones(rigid, 0.0008, 0.015, 0.15, n_scan=1351)
    zf = zones(FlexibleLinear(case, 2), 0.0008, 0.015, 0.15, n_scan=1351)
    nr, nf = _by_name(zr), _by_name(zf)
    res["gamma_0.0008"] = {
        "paper_width_rpm": paper.LAB_WIDTHS_0_0008,
        "rigid": _zone_rows(zr), f"{FLEXIBLE} N=2": _zone_rows(zf),
        "edge_difference_percent": {
            k: [100 * (nf[k]["nu_lo"] - nr[k]["nu_lo"]) / nr[k]["nu_lo"],
                100 * (nf[k]["nu_hi"] - nr[k]["nu_hi"]) / nr[k]["nu_hi"]]
            for k in ("I", "II", "III", "IV") if k in nr and k in nf},
    }
    res["flexible_zones"] = {
        "fig7_gamma_0.001": _zone_rows(zones(flex, 0.001, 0.70, 0.86, n_scan=1601)),
        "fig8_gamma_0.001": _zone_rows(zones(flex, 0.001, 1.50, 1.62, n_scan=1201)),
    }
    damped = case.with_damping_ratio(0.01)
    res["zeta_0.01"] = {
        "fig9_rigid_gamma_0.0008": _zone_rows(zones(RigidLinear(damped), 0.0008, 0.015, 0.15, n_scan=1351)),
        "fig10_gamma_0.001": _zone_rows(zones(FlexibleLinear(damped, 3), 0.001, 0.70, 0.86, n_scan=1601)),
        "fig10_gamma_0.0021": _zone_rows(zones(FlexibleLinear(damped, 3), 0.0021, 0.70, 0.86, n_scan=1601)),
        "fig11_gamma_0.001": _zone_rows(zones(FlexibleLinear(damped, 3), 0.001, 1.50, 1.62, n_scan=1201)),
    }
    res["flutter_vs_monodromy"] = flutter_vs_monodromy(rigid, [0.5, 1.0, 1.5, 2.0])
    res["charts"] = {
        "fig5": _chart(rigid, out, "fig5_rigid", (0.015, 0.15, 271), (0.0, 0.0012, 121)),
        "fig6": _chart(FlexibleLinear(case, 2), out, "fig6_flexible", (0.015, 0.15, 136), (0.0, 0.0012, 61)),
        "fig7": _chart(flex, out, "fig7_flexible", (0.70, 0.86, 161), (0.0, 0.0021, 85)),
        "fig9": _chart(RigidLinear(damped), out, "fig9_rigid_zeta0.01", (0.015, 0.15, 271),
                       (0.0, 0.0012, 121), " (zeta = 0.01)"),
    }
    return res


def automotive(case: Case, out: Path):
    res = {}
    rigid, flex = RigidLinear(case), FlexibleLinear(case, 2)
    widths = {}
    for g in (0.0002, 0.0003, 0.0004, 0.0005):
        widths[f"{g:g}"] = {k: v["width_rpm"] for k, v in _by_name(zones(rigid, g, 0.01, 0.12, n_scan=1101)).items()}
    res["widths_by_gamma_rigid"] = widths
    res["paper_width_rpm"] = paper.AUTO_WIDTHS_0_0002
    res["gamma_0.0002"] = {"rigid": _zone_rows(zones(rigid, 0.0002, 0.01, 0.12, n_scan=1101)),
                           f"{FLEXIBLE} N=2": _zone_rows(zones(flex, 0.0002, 0.01, 0.12, n_scan=1101))}
    res["fig13_gamma_0.0006"] = _zone_rows(zones(flex, 0.0006, 0.3, 1.0, n_scan=1401))
    res["fig13_gamma_0.00075"] = _zone_rows(zones(flex, 0.00075, 0.3, 1.0, n_scan=1401))
    strong = case.replace(cx=5.0, cy=5.0)
    res["fig14"] = {
        "rigid": _chart(RigidLinear(strong), out, "fig14_rigid_C5", (0.01, 0.1, 181), (0.0, 0.001, 101),
                        " (Cx = Cy = 5 N s/m)"),
        FLEXIBLE: _chart(FlexibleLinear(strong, 2), out, "fig14_flexible_C5", (0.01, 0.1, 91),
                           (0.0, 0.001, 51), " (Cx = Cy = 5 N s/m)"),
    }
    res["flutter_vs_monodromy"] = flutter_vs_monodromy(flex, [0.3, 0.5, 0.7, 1.0])
    res["charts"] = {"fig12": _chart(flex, out, "fig12_flexible", (0.01, 0.1, 181), (0.0, 0.0005, 51))}
    return res


def run(case: Case, out: Path):
    machine = paper.machine(case)
    if machine == "laboratory":
        return laboratory(case, out)
    if machine == "automotive":
        return automotive(case, out)
    return None


def render(s6: dict, machine: str) -> list[str]:
    """Markdown lines for the report."""
    L = ["## Section 6: parametric zones by the monodromy matrix", ""]

    def zone_table(rows, title):
        out = [f"**{title}**", "", "| zone | kind | nu_lo | nu_hi | width (rpm) |", "|---|---|---|---|---|"]
        out += [f"| {r['label']} | {r['kind']} | {r['nu_lo']:.5f} | {r['nu_hi']:.5f} | {r['width_rpm']:.1f} |"
                for r in rows]
        if not rows:
            out.append("| (none) | | | | |")
        return out + [""]

    if machine == "laboratory":
        g = s6["gamma_0.0008"]
        L += [f"Paper widths at Gamma = 0.0008 (rpm): {g['paper_width_rpm']}", ""]
        L += zone_table(g["rigid"], "Rigid, Gamma = 0.0008")
        L += zone_table(g[f"{FLEXIBLE} N=2"], "Flexible N = 2, Gamma = 0.0008")
        L += ["Edge difference flexible vs rigid (%, lo / hi): " + ", ".join(
            f"{k}: {v[0]:+.2f} / {v[1]:+.2f}" for k, v in g["edge_difference_percent"].items()), ""]
        for key, rows in s6["flexible_zones"].items():
            L += zone_table(rows, f"Flexible N = 3, {key}")
        for key, rows in s6["zeta_0.01"].items():
            L += zone_table(rows, f"zeta = 0.01, {key}")
    else:
        L += [f"Paper widths at Gamma = 0.0002 (rpm): {s6['paper_width_rpm']}", "",
              "| Gamma | " + " | ".join(["I", "III", "II", "IV"]) + " |", "|---|---|---|---|---|"]
        for g, w in s6["widths_by_gamma_rigid"].items():
            L.append(f"| {g} | " + " | ".join(f"{w[k]:.1f}" if k in w else "-" for k in ("I", "III", "II", "IV")) + " |")
        L.append("")
        L += zone_table(s6["gamma_0.0002"]["rigid"], "Rigid, Gamma = 0.0002")
        L += zone_table(s6["gamma_0.0002"][f"{FLEXIBLE} N=2"], "Flexible N = 2, Gamma = 0.0002")
        for g in ("0.0006", "0.00075"):
            L += zone_table(s6[f"fig13_gamma_{g}"], f"Flexible N = 2, Gamma = {g}, nu 0.3..1 (Fig 13)")
        for k, v in s6["fig14"].items():
            L.append(f"Cx = Cy = 5 N s/m, {k}: lowest unstable Gamma on the chart (nu <= 0.1): "
                     f"{v['min_unstable_gamma']}")
        L.append("")
    L += ["**Flutter boundary: section 5 against the monodromy matrix**", "",
          "| nu | Gamma_f (eqs 35-37) | Gamma_f (monodromy) | difference |", "|---|---|---|---|"]
    L += [f"| {r['nu']:g} | {r['gamma_f_section5']:.6f} | {r['gamma_f_monodromy']:.6f} | "
          f"{100 * r['relative_difference']:+.3f} % |" for r in s6["flutter_vs_monodromy"]]
    L.append("")
    for key, c in s6["charts"].items():
        L += [f"![{key}]({c['figure']}) (error estimate {c['error_estimate']:.1e}, Liouville max "
              f"{c['liouville_max']:.1e})", ""]
    if "fig14" in s6:
        L += [f"![fig14]({s6['fig14']['rigid']['figure']})", ""]
    return L
