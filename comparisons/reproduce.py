"""Reproduction of the paper's reduced-model results (sections 5, 7, 8) for one case.

``ujoint reproduce --case lab --out DIR`` runs :func:`run` and writes ``DIR/report.md``,
``DIR/results.json`` and PNG figures. Each part is written as soon as it is finished
(atomically: temporary file and rename), so a killed run keeps what it had completed.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from reduced_models import FlexibleLinear, RigidLinear, RigidNonlinear
from reduced_models.campbell import campbell
from reduced_models.flutter import flutter_boundary, flutter_eigenvalues, growth_margin
from reduced_models.frequencies import natural_frequencies
from reduced_models.plotting import plot_response, save
from ujoint.cases import Case
from ujoint.errors import InputError
from ujoint.models import FLEXIBLE, RIGID_LINEAR, RIGID_NONLINEAR
from ujoint.paths import atomic_write

from . import paper, section6, torque_study
from .growth import linear_growth_r2
from .runs import Run, simulate_all

# the parts of a report, in the order run() makes them
_PARTS = ("frequencies", "campbell", "flutter", "section6", "responses", "torque")


def _pct(ours, theirs):
    return 100.0 * (ours - theirs) / theirs


# ---------------------------------------------------------------------------------------
def frequency_table(case: Case, terms=(1, 2, 3, 4, 5, 6)):
    """nu_n at nu = 0 for the rigid model and the flexible model with N terms."""
    rows = {"rigid": natural_frequencies(RigidLinear(case)).nu_n[:2].tolist()}
    for n in terms:
        rows[f"{FLEXIBLE} N={n}"] = natural_frequencies(FlexibleLinear(case, n)).nu_n[:4].tolist()
    return {"paper": list(paper.NATURAL_FREQUENCIES.get(paper.machine(case), ())), "models": rows}


def flutter_part(case: Case, out: Path, nu_hi: float):
    nus = np.linspace(nu_hi / 100, nu_hi, 100)
    fig_ax = None
    res = {}
    for model in (RigidLinear(case), FlexibleLinear(case, 3)):
        fr = flutter_boundary(model, nus, gamma_max=1.0)
        fig_ax = fr.plot(ax=fig_ax, label=model.name)
        inside = nus <= case.nu_max
        res[model.name] = {
            "min_gamma_f_in_speed_range": float(np.min(fr.gamma_f[inside])),
            "outside_box": fr.outside_box(),
        }
    save(fig_ax, out / "flutter.png")
    # zero damping: unstable at every sampled point, and the closed form of section 5
    undamped = case.replace(cx=0.0, cy=0.0)
    margins = [growth_margin(m, nu, g) for m in (RigidLinear(undamped), FlexibleLinear(undamped, 3))
               for nu in (0.02, 0.1, 0.5, 1.0, 2.0) for g in (1e-6, 1e-4, 1e-3, 1e-2)]
    res["zero_damping_min_margin"] = float(min(margins))
    res["zero_damping_all_unstable"] = bool(min(margins) > 0)
    res["closed_form_error"] = closed_form_error(case)
    res["figure"] = "flutter.png"
    return res


def closed_form_root(case: Case, nu: float, gamma: float):
    """Section 5 root for K~x = K~y = K~ and C~x = C~y = C~ (the case's y values)."""
    K, C, eta = case.Ky_t, case.Cy_t, case.eta
    return (-C + 1j * eta * nu + np.sqrt((C * C - nu * nu * eta * eta - 4 * K)
                                         + (4 * gamma - 2 * C * nu * eta) * 1j)) / (2 * nu)


def closed_form_error(case: Case) -> float:
    sym = case.replace(kx=case.ky, cx=case.cy)
    worst = 0.0
    for nu in (0.05, 0.5, 2.0):
        for gamma in (1e-4, 1e-3):
            lam = flutter_eigenvalues(RigidLinear(sym), nu, gamma)
            ref = closed_form_root(sym, nu, gamma)
            worst = max(worst, float(np.min(np.abs(lam - ref)) / abs(ref)))
    return worst


# ---------------------------------------------------------------------------------------
def response_part(case: Case, out: Path, revolutions: int):
    res = {}
    homog = case.replace(alpha0=0.0, delta0=0.0)
    x0 = tuple(np.radians([1.0, 1.0]))  # bearing-end angles
    g = paper.FIG15["gamma"]

    # Fig 15: parametric zone I, linear unbounded, non-linear bounded; and a speed sweep.
    nus = (0.066, 0.0663, 0.0666, 0.0668, 0.067, 0.0672)
    lin, *done = simulate_all(
        [Run(RigidLinear(homog), paper.FIG15["nu"], g, 150, x0)]
        + [Run(RigidNonlinear(homog), nu, g, revolutions, x0) for nu in
           (paper.FIG15["nu"],) + nus], label="fig15")
    nl = done[0]
    ax = plot_response(nl, ["gamma", "beta"])
    save(ax, out / "fig15_nonlinear.png")
    sweep = {f"{nu:g}": math.degrees(r.peak("gamma")) for nu, r in zip(nus, done[1:])}
    res["fig15"] = {
        "linear_growth_factor_150rev": lin.peak("gamma", 0.1) / math.radians(1.0),
        "nonlinear_peak_deg": math.degrees(nl.peak("gamma")),
        "nonlinear_final_amplitude_deg": math.degrees(nl.amplitude("gamma")),
        "nonlinear_peak_deg_by_nu": sweep,
        "paper_deg": paper.FIG15["amplitude_deg"],
        "figure": "fig15_nonlinear.png",
    }

    # Section 8: forced response from rest, at the printed candidate point and at our own
    # nu_n2 / 2 (eq 41 with this model's frequency).
    nu_n2 = natural_frequencies(RigidLinear(case)).nu_n[1]
    forced = {}
    points = (("paper_nu_0.0605", paper.FORCED["nu_candidate"]),
              ("model_nu_n2_over_2", nu_n2 / 2), ("off_resonance_0.04", paper.FORCED["nu_off"]))
    models = {RIGID_LINEAR: RigidLinear(case), RIGID_NONLINEAR: RigidNonlinear(case),
              FLEXIBLE: FlexibleLinear(case, 3)}
    done = iter(simulate_all([Run(m, nu, g, revolutions) for _, nu in points
                              for m in models.values()], label="forced response"))
    for label, nu in points:
        runs = {k: next(done) for k in models}
        entry = {"nu": nu}
        for name, r in runs.items():
            entry[name] = {
                "beta_final_amplitude_deg": math.degrees(r.amplitude("beta")),
                "gamma_final_amplitude_deg": math.degrees(r.amplitude("gamma")),
                "beta_peak_deg": math.degrees(r.peak("beta")),
                "midspan_U_final_amplitude_mm": 1e3 * r.amplitude("U@0.5"),
                "midspan_V_final_amplitude_mm": 1e3 * r.amplitude("V@0.5"),
                "midspan_U_mean_mm": 1e3 * r.mean("U@0.5"),
                "midspan_V_mean_mm": 1e3 * r.mean("V@0.5"),
            }
        r2, slope = linear_growth_r2(runs[RIGID_LINEAR], ("beta",), 30)
        entry["linear_growth_r2_first_30rev"] = r2
        ax = plot_response(runs[RIGID_LINEAR], ["beta"], label="linear")
        plot_response(runs[RIGID_NONLINEAR], ["beta"], ax=ax, label="non-linear")
        fname = f"forced_{label}.png"
        save(ax, out / fname)
        entry["figure"] = fname
        forced[label] = entry
    res["forced"] = forced
    res["forced"]["static_midspan_mm"] = static_midspan(case, g)
    res["forced"]["paper"] = paper.FORCED
    return res


def static_midspan(case: Case, gamma: float):
    """Mid-span deflection (mm) under the constant part of the joint moments (K0 q = f0)."""
    out = {}
    for label, model in (("rigid", RigidLinear(case)), (f"{FLEXIBLE} N=1", FlexibleLinear(case, 1)),
                         (f"{FLEXIBLE} N=3", FlexibleLinear(case, 3))):
        pc = model.coefficients(1.0, gamma)
        q = np.linalg.solve(pc.K0 + pc.Kp, pc.f0)
        obs = model.observe(np.concatenate([q, 0 * q])[:, None], stations=(0.5,))
        out[label] = {"U": 1e3 * float(obs["U@0.5"][0]), "V": 1e3 * float(obs["V@0.5"][0])}
    return out


def campbell_figure(case: Case, out: Path, nu_hi: float):
    nus = np.geomspace(0.01, nu_hi, 60)
    ax = campbell(FlexibleLinear(case, 3), nus).plot(n_modes=4)
    save(ax, out / "campbell.png")
    return "campbell.png"


# ---------------------------------------------------------------------------------------
def run(case: Case, out: Path, revolutions: int = 1500, progress=print):
    """Run every part for ``case``; returns the results dict (also in results.json)."""
    out.mkdir(parents=True, exist_ok=True)
    results = {"case": case.name, "groups": case.groups(), "gamma_max": case.gamma_max,
               "paper_machine": paper.machine(case)}
    given = case
    # The paper's results are reproduced with its own flexible model (eq 31 as printed);
    # the consistent model's conclusions follow in the torque part, side by side.
    case = case.replace(torque_form="paper", load="follower")

    def done(key, value):
        results[key] = value
        try:
            atomic_write(out / "results.json", json.dumps(results, indent=1, default=float))
            atomic_write(out / "report.md", render(results))
        except InputError as exc:  # the disk failed after the work: say what is where
            earlier = [k for k in results if k in _PARTS and k != key]
            raise InputError(f"reproduce: part '{key}' was computed but not saved ({exc}); "
                             + (f"{out} holds the parts before it ({', '.join(earlier)})"
                                if earlier else "nothing was saved")) from None
        progress(f"[reproduce] {case.name}: {key} done")

    # the speed range of the flutter and Campbell figures: the case's, and at least up to the
    # first bending critical speed (nu = 1)
    nu_hi = max(case.nu_max, 1.0)
    done("frequencies", frequency_table(case))
    done("campbell", campbell_figure(case, out, nu_hi))
    done("flutter", flutter_part(case, out, nu_hi))
    if paper.machine(case):  # the paper's section 6 and 7-8 points, for the paper's machines
        done("section6", section6.run(case, out))
    if paper.machine(case) == "laboratory":
        done("responses", response_part(case, out, revolutions))
    done("torque", torque_study.run(given, out))
    return results


def render(results) -> str:
    """report.md from the results dict (tables in the README are copied from here)."""
    lines = [f"# Reduced-model reproduction: {results['case']}", ""]
    if "frequencies" in results:
        f = results["frequencies"]
        lines += ["## Natural frequencies at nu = 0 (Gamma = 0)", "",
                  "| model | nu_n1 | nu_n2 | nu_n3 | nu_n4 |", "|---|---|---|---|---|"]
        if f["paper"]:
            lines.append("| paper | " + " | ".join(f"{x:.3f}" for x in f["paper"]) + " |")
        for name, vals in f["models"].items():
            cells = []
            for j, v in enumerate(vals):
                cell = f"{v:.5f}"
                if f["paper"]:
                    cell += f" ({_pct(v, f['paper'][j]):+.2f} %)"
                cells.append(cell)
            cells += [""] * (4 - len(cells))
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
        lines.append("")
    if "flutter" in results:
        fl = results["flutter"]
        lines += ["## Flutter (eqs 35-37)", "", "| model | min Gamma_f over the speed range | "
                  "outside practical box |", "|---|---|---|"]
        for name in (RIGID_LINEAR, FLEXIBLE):
            lines.append(f"| {name} | {fl[name]['min_gamma_f_in_speed_range']:.5f} | "
                         f"{fl[name]['outside_box']} |")
        lines += ["", f"Zero damping: unstable at every sampled point: "
                  f"{fl['zero_damping_all_unstable']} (smallest growth margin "
                  f"{fl['zero_damping_min_margin']:.2e} per unit tau). Closed-form root of "
                  f"section 5 matched to {fl['closed_form_error']:.1e} relative.", "",
                  f"![flutter]({fl['figure']})", ""]
    if "responses" in results:
        r = results["responses"]
        f15 = r["fig15"]
        lines += ["## Fig 15: Gamma = 0.0002, nu = 0.067 (alpha0 = delta0 = 0, 1 deg initial)", "",
                  f"Linear model: |gamma| grew by a factor {f15['linear_growth_factor_150rev']:.3g} "
                  f"in 150 revolutions. Non-linear model: bounded, peak "
                  f"{f15['nonlinear_peak_deg']:.1f} deg, final half-amplitude "
                  f"{f15['nonlinear_final_amplitude_deg']:.1f} deg (paper: about "
                  f"{f15['paper_deg']:.0f} deg).", "",
                  "| nu | " + " | ".join(f15["nonlinear_peak_deg_by_nu"]) + " |",
                  "|---|" + "---|" * len(f15["nonlinear_peak_deg_by_nu"]),
                  "| peak gamma (deg) | " + " | ".join(
                      f"{v:.1f}" for v in f15["nonlinear_peak_deg_by_nu"].values()) + " |", "",
                  f"![fig15]({f15['figure']})", ""]
        lines += ["## Section 8: forced response from rest, Gamma = 0.0002", "",
                  "| point | nu | model | beta amplitude (deg) | gamma amplitude (deg) | "
                  "mid-span U amplitude (mm) | mid-span V amplitude (mm) |",
                  "|---|---|---|---|---|---|---|"]
        for label, e in r["forced"].items():
            if not isinstance(e, dict) or "nu" not in e:
                continue
            for m in (RIGID_LINEAR, RIGID_NONLINEAR, FLEXIBLE):
                v = e[m]
                lines.append(f"| {label} | {e['nu']:.5f} | {m} | {v['beta_final_amplitude_deg']:.2f} | "
                             f"{v['gamma_final_amplitude_deg']:.2f} | "
                             f"{v['midspan_U_final_amplitude_mm']:.2f} | "
                             f"{v['midspan_V_final_amplitude_mm']:.2f} |")
        lines.append("")
        st = r["forced"]["static_midspan_mm"]
        lines += ["Static mid-span deflection under the mean joint moments (mm): " + ", ".join(
            f"{k}: U = {v['U']:.3f}, V = {v['V']:.3f}" for k, v in st.items()), ""]
        for label, e in r["forced"].items():
            if isinstance(e, dict) and "figure" in e:
                lines += [f"![{label}]({e['figure']})", ""]
    if results.get("section6"):
        lines += section6.render(results["section6"], results["paper_machine"])
    if "torque" in results:
        lines += torque_study.render(results["torque"], results["gamma_max"])
    if "campbell" in results:
        lines += ["## Campbell diagram (flexible, N = 3)", "", f"![campbell]({results['campbell']})", ""]
    return "\n".join(lines)
