"""report.md: the summary table first, then each check with its machines, verdicts and
figure."""

from __future__ import annotations

import math

from comparisons.check import CHECKS, CheckResult


def _verdict_text(r: CheckResult) -> str:
    if r.status == "pass":
        return "pass"
    if r.status == "not applicable":
        return "n/a"
    return f"**{r.status.upper()}**"


def _paper_cell(v) -> str:
    if v.model_failure:
        return f"{v.metric}: model failure"
    ref = f" ({v.reference_name} {float(v.reference):.4g})" if v.reference is not None else ""
    return f"{v.metric} {float(v.value):.4g}{ref}"


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _machine_text(ideal: dict, case_ideal: dict | None) -> str:
    """An idealization, as the fields that differ from the case's (or in full)."""
    if case_ideal is None:
        return "; ".join(f"{k} {v}" for k, v in ideal.items())
    diff = {k: v for k, v in ideal.items() if case_ideal.get(k) != v}
    return "the case's" if not diff else "the case's, except " + "; ".join(
        f"{k} {v}" for k, v in diff.items())


def render(results, quick, cases=None) -> str:
    """report.md: the one-screen summary first, then each check with its verdicts and figure.
    Each case's idealization heads the report (``cases``: name -> idealization dict, else
    from the results), and each check says which machine each of its comparisons ran."""
    n = {s: sum(r.status == s for r in results) for s in ("pass", "fail", "error", "not applicable")}
    head = (f"{n['pass']} passed, {n['fail']} failed, {n['error']} could not run, "
            f"{n['not applicable']} not applicable")
    if cases is None:
        cases = {r.case: r.details.get("idealization") for r in results
                 if r.details.get("idealization")}
    ideal_lines = []
    for name, ideal in cases.items():
        text = "; ".join(f"{k} {v}" for k, v in ideal.items())
        ideal_lines.append(f"Idealization of **{name}** (every comparison runs one machine; "
                           f"where a row runs another, it says so): {text}.")
    lines = ["# Cross-validation report" + (" (quick)" if quick else ""), "", *ideal_lines,
             "", f"**{head}.**", "",
             "| check | case | verdict | key figure (the verdict closest to failing, or why not run) | the paper |",
             "|---|---|---|---|---|"]
    for r in results:
        # the paper's column only for the paper's machines; another case's comparisons with
        # the paper's formulas (eq 6) are in its details
        pv = r.paper_verdicts if r.reference else []
        ptxt = "-" if not pv else ("agrees" if r.paper_agrees else "differs") + ": " + "; ".join(
            _paper_cell(v) for v in ([x for x in pv if not x.passed] or pv)[:2])
        lines.append(f"| {r.name} | {r.case} | {_verdict_text(r)} | {_cell(r.key_figure())} | "
                     f"{_cell(ptxt)} |")
    lines.append("")
    for r in results:
        doc = CHECKS[r.name].doc if r.name in CHECKS else ""
        lines += [f"## {r.name} ({r.case}): {_verdict_text(r)}", "", " ".join(doc.split()), ""]
        if r.reason:
            lines += [f"**{'Not applicable' if r.status == 'not applicable' else 'Reason'}:** "
                      f"{r.reason}", ""]
        case_ideal = cases.get(r.case)
        for group, mach in r.machines.items():
            note = f" ({mach['note']})" if mach.get("note") else ""
            lines.append(f"Machine of {group} ({', '.join(mach['models'])}): "
                         f"{_machine_text(mach['idealization'], case_ideal)}{note}.")
        for row, why in r.not_run:
            lines.append(f"Not run, {row}: {why}")
        if r.machines or r.not_run:
            lines.append("")
        if r.verdicts:
            lines += ["| metric | value | reference | tolerance | deviation | verdict |",
                      "|---|---|---|---|---|---|"]
            for v in r.verdicts:
                val = "model failure: " + (v.failure or "no value") if v.model_failure \
                    else f"{float(v.value):.6g} {v.unit}"
                refv = f"{v.reference_name} {float(v.reference):.6g}" if v.reference is not None \
                    and math.isfinite(v.reference) else v.reference_name or "-"
                tol = {"rel": lambda t: f"{100 * t:.3g} %", "abs": lambda t: f"{t:.3g} {v.unit}",
                       "at_most": lambda t: f"<= {t:.3g}", "at_least": lambda t: f">= {t:.3g}",
                       "same_sign": lambda t: "same sign"}[v.comparison](v.tolerance)
                dev = "-" if v.deviation is None or v.comparison not in ("rel", "abs") else (
                    f"{100 * v.deviation:.3g} %" if v.comparison == "rel" else f"{v.deviation:.3g}")
                word = "pass" if v.passed else "**FAIL**"
                if not v.counts:
                    word = ("agrees" if v.passed else "differs") + (
                        " (beside, not counted)" if v.beside else " (paper, not counted)")
                lines.append(f"| {_cell(v.metric)} | {_cell(val)} | {_cell(refv)} | {tol} | {dev} | "
                             f"{word} |")
            lines.append("")
        if r.summary:
            lines += [f"Result: {r.summary}", ""]
        if r.work.get("chunks"):
            w = r.work
            lines += [f"Work: {w['chunks']} chunks in {w['sweeps']} sweeps, {w['cached']} from "
                      f"the cache ({', '.join(w['backend'])}); {r.seconds:.0f} s.", ""]
        if r.figure:
            lines += [f"![{r.name}]({r.figure})", ""]
    return "\n".join(lines)
