"""``ujoint design``'s report: design.md, design.json and its figures (a Campbell diagram with
the tongues, one stability chart per least change), written as each part is done."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from comparisons import paper, points
from comparisons.design import (
    CHANGES,
    FLUTTER_TOP,
    WINDOW,
    DesignResult,
    design,
    frozen,
    with_hill,
)
from reduced_models.campbell import campbell_diagram
from reduced_models.stability import chart
from ujoint import models
from ujoint.cases import Case
from ujoint.paths import atomic_write

N_CAMPBELL = 400  # speeds of the Campbell diagram
N_CHART = (161, 31)  # speeds and torques of a change's chart


def _save(ax, path: Path):
    from ujoint.plotting import figure_bytes

    atomic_write(path, figure_bytes(ax))


def campbell_figure(case: Case, model_name: str, out: Path, options=None) -> tuple[str, dict]:
    """The Campbell diagram with the tongues at gamma_max over the widened operating speeds."""
    lo, hi = points.operating_speeds(case)
    model = models.make(model_name, case, **(options or {}))
    nus = np.geomspace(lo / WINDOW, hi * WINDOW, N_CAMPBELL)
    res = with_hill(campbell_diagram, model, nus, case.gamma_max, box=(lo, hi, case.gamma_max))
    res.zones = paper.name_zone_rows(case, res.zones)
    _save(res.plot(), out / "campbell.png")
    return "campbell.png", res._view()


def change_chart(case: Case, model_name: str, change: dict, out: Path,
                 options=None) -> str | None:
    """The stability chart at a change's least value (the box drawn), or None where the
    change found none."""
    if change["status"] not in ("cleared", "clear already") or change["x"] is None:
        return None
    spec = CHANGES[change["change"]]
    changed = spec.apply(case, change["x"])
    lo, hi = points.operating_speeds(case)
    grid = (np.geomspace(lo / WINDOW, hi * WINDOW, N_CHART[0]),
            np.linspace(0.0, 1.5 * case.gamma_max, N_CHART[1]))
    model = models.make(model_name, changed, **(options or {}))
    ch = with_hill(chart, model, *grid)
    ax = paper.name_chart(case, ch).plot(box=False)
    ax.set_xscale("log")  # the range spans decades of speed; the low zones are narrow
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((lo, 0), hi - lo, case.gamma_max, fill=False, ls="--", color="k",
                           lw=1.2))
    ax.set_title(f"{case.name}, {model_name}: {change['describe']} (operating box dashed)",
                 fontsize=8)
    name = f"change_{spec.name}.png"
    _save(ax, out / name)
    return name


def _pct(x):
    return "-" if x is None else f"{x:+.1f} %"


def render(res: DesignResult, case: Case) -> str:
    """design.md: one table of margins, the Campbell figure, one chart per change, the rules
    of thumb, Fig 14 where the case is the paper's automotive shaft."""
    b = res.box
    L = [f"# Design answers: {case.name} ({res.model})", "",
         f"Operating range: nu {b['nu'][0]:.4g} to {b['nu'][1]:.4g} ({b['rpm'][0]:.0f} to "
         f"{b['rpm'][1]:.0f} rpm), Gamma 0 to {b['gamma'][1]:.4g} (0 to {b['torque'][1]:.4g} N m).",
         "",
         ("**The range is clear**" if res.clear else "**The range is NOT clear**") +
         f": the largest spectral radius over it is 1 {res.excess['excess']:+.3g} (beyond the "
         f"tolerance) at nu = {res.excess['nu']:.5g} ({case.rpm(res.excess['nu']):.0f} rpm), "
         f"Gamma = {res.excess['gamma']:.4g}.", "",
         *[f"**Note.** {n}" for n in res.notes], *([""] if res.notes else []),
         "## Margins from the range to every zone", "",
         "Each tongue where it first appears (labels: eqs 39-40, the paper's numerals where the "
         "case is the paper's), its onset torque (the tongue's tip), and its margins: in torque "
         "(onset against gamma_max) and in speed (the zone at gamma_max against the range, % "
         "of the nearer edge; '-' where they overlap).", "",
         "| zone | status | onset Gamma | onset torque (N m) | torque margin | at gamma_max (nu) "
         "| speed margin |", "|---|---|---|---|---|---|---|"]
    for r in res.margins:
        at = r["at_gamma_max"]
        where = "closed" if at is None else f"{at['nu'][0]:.5g}..{at['nu'][1]:.5g}"
        if not np.isfinite(r["onset_gamma"]):
            L.append(f"| {r['label']} | {r['status']} | none up to {FLUTTER_TOP:g} x gamma_max "
                     "| - | - | - | - |")
            continue
        L.append(f"| {r['label']} | {r['status']} | {r['onset_gamma']:.4g} | "
                 f"{r['onset_torque']:.4g} | {_pct(r['torque_margin_pct'])} | "
                 f"{'-' if r['kind'] == 'flutter boundary' else where} | "
                 f"{_pct(r['speed_margin_pct'])} |")
    if not res.margins:
        L.append("| (no zone) | | | | | | |")
    L += ["", "## Campbell diagram with the tongues", "",
          "At-speed frequencies (each line tracked by its mode shape), the 1x, 2x and 4x lines, "
          "the zones open at gamma_max (bands, o where the line meets its k x line) and below "
          "them the tongues from zero torque.", ""]
    if res.campbell:
        L += [f"![Campbell]({res.campbell})", ""]
    L += ["## The least change that clears the range", "",
          "Each variable alone, moved from the case's value in the direction that helps until "
          "the box excess changes sign, then located by Brent's method (0.1 %).", "",
          "The margins left at the least value: the least torque margin over the tongues at "
          "the range's speeds, and the least speed margin of those outside it.", "",
          "| change | status | value | box excess at the case | torque margin left | speed "
          "margin left |", "|---|---|---|---|---|---|"]
    for c in res.changes:
        e = c.get("excess_at_case")
        left = c.get("remaining") or {}
        tm = ("-" if left.get("torque_margin_pct") is None else
              f"{left['torque_margin_pct']:+.1f} % ({left['torque_zone']})")
        sm = ("-" if left.get("speed_margin_pct") is None else
              f"{left['speed_margin_pct']:+.1f} % ({left['speed_zone']})")
        L.append(f"| {c['text']} | {c['status']} | {c['describe']} | "
                 f"{'-' if e is None else format(e, '+.3g')} | {tm} | {sm} |")
    L.append("")
    for c in res.changes:
        fig = res.figures.get(c["change"])
        if fig:
            L += [f"![{c['change']}]({fig})", ""]
    L += ["## Rules of thumb beside the Floquet answer", "", "| rule | verdict | detail | flag |",
          "|---|---|---|---|"]
    for r in res.rules:
        L.append(f"| {r['rule']} | {r['verdict']} | {r['detail']} | {r['flag'] or ''} |")
    L.append("")
    if res.fig14:
        f = res.fig14
        L += ["## The paper's Fig 14: is ten times the damping enough?", "",
              f"The paper: with Cx = Cy = {f['paper_damping']:g} N s/m (zeta "
              f"{f['paper_zeta'][0]:g}, {f['paper_zeta'][1]:g}) zones I and III start above the "
              f"yield torque Gamma = {f['gamma_yield']:g}. Here ({f['model']}) that damping "
              f"gives zeta {f['zeta_at_paper_damping'][0]:.3g}, "
              f"{f['zeta_at_paper_damping'][1]:.3g}.", "",
              "| zone | onset Gamma at the paper's damping | least Cx = Cy (N s/m) | zeta there |",
              "|---|---|---|---|"]
        for k, z in f["zones"].items():
            L.append(f"| {k} | {z['onset_at_paper_damping']:.4g} | {z['least_damping']:.4g} | "
                     f"{z['zeta_at_least'][0]:.3g}, {z['zeta_at_least'][1]:.3g} |")
        L.append("")
    return "\n".join(L) + "\n"


def run(case: Case, out: Path, model_name: str | None = None, changes=None,
        progress=None, options: dict | None = None) -> DesignResult:
    """Everything, written into ``out`` (design.json first, then each figure as it is made,
    design.md last)."""
    say = progress or (lambda text: None)
    case = frozen(case)
    out.mkdir(parents=True, exist_ok=True)
    res = design(case, model_name, changes, progress=say, options=options)
    atomic_write(out / "design.json", json.dumps(res.to_dict(), indent=1).encode())
    say("design: Campbell diagram")
    res.campbell, _ = campbell_figure(case, res.model, out, res.options)
    say("design: charts")
    for c in res.changes:
        fig = change_chart(case, res.model, c, out, res.options)
        if fig:
            res.figures[c["change"]] = fig
    atomic_write(out / "design.json", json.dumps(res.to_dict(), indent=1).encode())
    atomic_write(out / "design.md", render(res, case).encode())
    return res
