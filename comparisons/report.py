"""report.md: the safety of the practical box first, then the summary table, then each check
with its machines, verdicts and figure.

One status vocabulary everywhere (results.json, the report, the progress lines): pass; fail
(a verdict failed, a model's run that failed included: "model failure"); error (the check
itself could not run); not applicable (with the reason)."""

from __future__ import annotations

import math
import re

from comparisons.check import CHECKS, CheckResult

# a check's section lists at most this many verdicts: the failed ones first, then those
# closest to their tolerance; results.json has every one
MAX_ROWS = 12


def _verdict_text(r: CheckResult) -> str:
    return r.status if r.status in ("pass", "not applicable") else f"**{r.status}**"


def plain(doc: str) -> str:
    """A docstring as prose for a reviewer: no Sphinx roles, no literal markup, no private
    helper names (the code's business, not the report's)."""
    text = " ".join(doc.split())
    text = re.sub(r":\w+:`~?([^`]+)`", lambda m: m.group(1), text)
    text = text.replace("``", "")
    text = re.sub(r"\s*\((?:[\w.]*\.)?_\w+\)", "", text)  # "(_helper)" or "(module._helper)"
    text = re.sub(r"\b(?:[\w]+\.)*_[a-z]\w*\b", "a helper", text)
    return text


def with_units(text: str, scales) -> str:
    """``nu = 0.0669`` -> ``nu = 0.0669 (181 rpm)``, ``Gamma = 0.0008`` -> ``... (0.59 N m)``."""
    if not scales:
        return text
    rpm, torque = scales
    # one number (not a range "0.0358..0.0363", which is left as it is)
    num = r"([0-9]+(?:\.[0-9]+)?(?:[eE][+-]?[0-9]+)?)(?![0-9.]|\.\.)"
    text = re.sub(r"\bnu = " + num, lambda m: f"{m.group(0)} ({float(m.group(1)) * rpm:.4g} rpm)", text)
    return re.sub(r"\bGamma = " + num, lambda m: f"{m.group(0)} ({float(m.group(1)) * torque:.3g} N m)", text)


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


def render(results, quick, cases=None, safety=None, scales=None, thorough=False) -> str:
    """report.md: the safety of each case's practical box first (``safety``: name -> the
    dict of :func:`comparisons.safety.box_safety`, or ``{"error": why}``), the one-screen
    summary, then each check with its verdicts and figure. Each case's idealization heads
    the report (``cases``: name -> idealization dict, else from the results), and each check
    says which machine each of its comparisons ran. ``scales``: name -> (rpm per unit nu,
    N m per unit Gamma), shown beside nu and Gamma."""
    from comparisons.safety import summary_text

    scales = scales or {}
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
    safe_lines = []
    for name, sf in (safety or {}).items():
        safe_lines += [f"**{name}: the practical box could not be assessed**: {sf['error']}"
                       if "error" in sf else summary_text(sf), ""]
    depth = [w for w, on in (("quick", quick), ("thorough: the time responses' second opinions too",
                                               thorough)) if on]
    lines = ["# Cross-validation report" + (f" ({'; '.join(depth)})" if depth else ""), "",
             *(["**Is the practical box stable?**", "", *safe_lines] if safe_lines else []),
             "**The checks.**", "", *ideal_lines,
             "", f"**{head}.**", "",
             "| check | case | verdict | key figure (the verdict closest to failing, or why not run) | the paper |",
             "|---|---|---|---|---|"]
    for r in results:
        # the paper's column only for the paper's machines; another case's comparisons with
        # the paper's formulas (eq 6) are in its details
        pv = r.paper_verdicts if r.reference else []
        ptxt = "-" if not pv else ("agrees" if r.paper_agrees else "differs") + ": " + "; ".join(
            _paper_cell(v) for v in ([x for x in pv if not x.passed] or pv)[:2])
        lines.append(f"| {r.name} | {r.case} | {_verdict_text(r)} | "
                     f"{_cell(with_units(r.key_figure(), scales.get(r.case)))} | "
                     f"{_cell(ptxt)} |")
    lines.append("")
    for r in results:
        doc = CHECKS[r.name].doc if r.name in CHECKS else ""
        lines += [f"## {r.name} ({r.case}): {_verdict_text(r)}", "", plain(doc), ""]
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
            shown = r.verdicts
            if len(shown) > MAX_ROWS:
                failed = [v for v in shown if v.counts and not v.passed]
                rest = sorted((v for v in shown if v not in failed),
                              key=lambda v: -(v.ratio if v.ratio is not None else 0.0))
                shown = (failed + rest)[:max(MAX_ROWS, len(failed))]
            for v in shown:
                val = "model failure: " + (v.failure or "no value") if v.model_failure \
                    else f"{float(v.value):.6g} {v.unit}"
                refv = f"{v.reference_name} {float(v.reference):.6g}" if v.reference is not None \
                    and math.isfinite(v.reference) else v.reference_name or "-"
                tol = {"rel": lambda t: f"{100 * t:.3g} %", "abs": lambda t: f"{t:.3g} {v.unit}",
                       "at_most": lambda t: f"<= {t:.3g}", "at_least": lambda t: f">= {t:.3g}",
                       "same_sign": lambda t: "same sign"}[v.comparison](v.tolerance)
                dev = "-" if v.deviation is None or v.comparison not in ("rel", "abs") else (
                    f"{100 * v.deviation:.3g} %" if v.comparison == "rel" else f"{v.deviation:.3g}")
                word = "pass" if v.passed else "**fail**"
                if not v.counts:
                    word = ("agrees" if v.passed else "differs") + (
                        " (beside, not counted)" if v.beside else " (paper, not counted)")
                lines.append(f"| {_cell(with_units(v.metric, scales.get(r.case)))} | {_cell(val)} | "
                             f"{_cell(refv)} | {tol} | {dev} | {word} |")
            if len(shown) < len(r.verdicts):
                lines.append(f"\n{len(r.verdicts) - len(shown)} more verdicts, none failed, "
                             "are in results.json.")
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
