"""The runner: every selected check on every case, results.json and report.md written
atomically after each check (a killed run keeps what it had finished)."""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path

import comparisons.checks  # noqa: F401  (registers the checks)
from comparisons.check import CHECKS, CheckResult, applicability, checks_for, not_applicable, resolve
from comparisons.points import NotApplicable
from comparisons.report import render
from ujoint import sweep
from ujoint.cases import Case
from ujoint.errors import InputError, UjointError
from ujoint.paths import atomic_write
from ujoint.results import strict_json

SCHEMA = "ujoint.validate/3"

def run_check(name: str, case: Case, out: Path, quick: bool = True,
              thorough: bool = False) -> CheckResult:
    """Run one check on one case (not applicable: the reason instead); the result records
    the case's idealization, and the machines its comparisons ran. ``quick``: fewer points
    and no beam where it is slow; ``thorough``: the time responses' second opinions too
    (fitted growth, bisected zone edges, the beam's bending resonance in time), where the
    multipliers and the steady states decide."""
    name = resolve(name)
    why = applicability(name, case)
    if why is not None:
        return not_applicable(name, case, why)
    out.mkdir(parents=True, exist_ok=True)
    t = time.perf_counter()
    with sweep.recorded() as stats:
        try:
            res = CHECKS[name].run(case, out, quick, thorough)
        except NotApplicable as exc:  # found out only once the check had its numbers
            res = not_applicable(name, case, str(exc))
    res.seconds = time.perf_counter() - t
    res.work = sweep.summarize(stats)
    res.reference = getattr(case, "reference", None)  # a driveline is never the paper's
    res.details.setdefault("idealization", case.idealization.as_dict())
    return res


def plan(cases, only=None):
    """[(name, case, reason or None)] for every selected check on every case (without
    ``only``: the checks of the case's machine, a driveline's or a single joint's);
    InputError when nothing would run (an empty plan is never a pass)."""
    chosen = [resolve(n) for n in only] if only else None
    items = [(n, c, applicability(n, c)) for c in cases for n in (chosen or checks_for(c))]
    if not any(why is None for _, _, why in items):
        reasons = "; ".join(f"{n} on {c.name}: {why}" for n, c, why in items)
        raise InputError(f"validate: no check applies ({reasons or 'nothing selected'})")
    return items


class Heartbeat:
    """A line every ``every`` seconds of each check still running (a CI log must not go
    silent): ``text`` running from the start, :meth:`add` and :meth:`remove` for checks
    that run side by side."""

    def __init__(self, progress, text=None, every=30.0):
        self.progress, self.every = progress, every
        self.running: dict[str, list[float]] = {}  # text -> [its start, its last line]
        self.lock = threading.Lock()
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._beat, daemon=True)
        if text:
            self.add(text)

    def add(self, text):
        with self.lock:
            now = time.perf_counter()
            self.running[text] = [now, now]

    def remove(self, text):
        with self.lock:
            self.running.pop(text, None)

    def _beat(self):
        while not self.stop.wait(self.every / 5):
            now = time.perf_counter()
            with self.lock:
                due = [(text, t) for text, t in self.running.items() if now - t[1] >= self.every]
                for _, t in due:
                    t[1] = now
            for text, (t0, _) in due:
                self.progress(f"{text} still running ({now - t0:.0f} s)")

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.stop.set()
        self.thread.join()
        return False


def _run_or_error(name: str, case: Case, out: Path, quick: bool, thorough: bool) -> CheckResult:
    """:func:`run_check`, a solver that fails failing the check, loudly (its status
    "error" and the reason), not the run."""
    try:
        return run_check(name, case, out, quick, thorough)
    except UjointError as exc:
        return CheckResult(name=name, case=case.name, models=[], metrics={}, tolerance="-",
                           status="error", reason=f"the check could not run: {exc}")


def run_suite(cases, out: Path, quick: bool = False, only=None, progress=print,
              heartbeat: float = 30.0, thorough: bool = False):
    """Run the checks on every case; writes report.md and results.json after each.

    The checks run side by side, one per local worker process (:func:`ujoint.sweep.lanes`:
    two on two cores, each then computing its own sweeps), so that one check's serial
    stretches (a single long branch, a plot) do not leave the other cores idle; each
    check's numbers are those it gives alone. The long checks (:attr:`comparisons.check.
    Check.long`) start first; the results keep the plan's order whatever order the checks
    ran and finished in; ``--workers 1`` runs them one after the other."""
    from comparisons.safety import box_safety

    items = plan(cases, only)
    out.mkdir(parents=True, exist_ok=True)
    context = {"safety": {}, "scales": {c.name: (c.rpm(1.0), c.torque(1.0)) for c in cases}}
    for c in cases:  # the design question first: is the practical box stable?
        try:
            context["safety"][c.name] = box_safety(c)
        except UjointError as exc:
            context["safety"][c.name] = {"error": str(exc)}
        sf = context["safety"][c.name]
        progress(f"[validate] {c.name}: practical box " + (
            "could not be assessed" if "error" in sf else "stable" if sf["stable"] else
            f"NOT stable (worst growth {sf['worst']['growth_per_revolution']:+.3g} per revolution "
            f"at nu = {sf['worst']['nu']:.4g}, Gamma = {sf['worst']['gamma']:.3g})"))
    done = {}  # plan index -> result: what is written, in the plan's order
    for i, (n, c, why) in enumerate(items):
        if why is not None:
            done[i] = not_applicable(n, c, why)
            progress(f"[validate] {n} on {c.name}: not applicable ({why})")
    runnable = [i for i, (_, _, why) in enumerate(items) if why is None]
    tags = {i: f"[validate {k + 1}/{len(runnable)}] {items[i][0]} on {items[i][1].name}"
            for k, i in enumerate(runnable)}
    runnable.sort(key=lambda i: not CHECKS[items[i][0]].long)  # the long ones first (stable)
    tasks = [(items[i][0], items[i][1], out, quick, thorough) for i in runnable]
    with Heartbeat(progress, every=heartbeat) as beat:
        for event in sweep.side_by_side(_run_or_error, tasks, sweep.lanes(len(tasks)),
                                        label="validate"):
            i = runnable[event[1]]
            if event[0] == "start":
                progress(f"{tags[i]} ...")
                beat.add(tags[i])
                continue
            r = done[i] = event[2]
            beat.remove(tags[i])
            progress(f"{tags[i]}: {r.status} ({r.seconds:.0f} s)")
            write_results(out, [done[j] for j in sorted(done)], quick, context, thorough)
    return [done[i] for i in range(len(items))]


def write_results(out: Path, results, quick, context=None, thorough=False):
    """results.json and report.md; ``context``: ``{"safety": {case: ...}, "scales": {case:
    (rpm per nu, N m per Gamma)}}`` of :func:`run_suite`."""
    context = context or {}
    doc = {"schema": SCHEMA, "quick": quick, "thorough": thorough, "safety": context.get("safety", {}),
           "scales": context.get("scales", {}),
           "summary": {s: sum(r.status == s for r in results)
                       for s in ("pass", "fail", "error", "not applicable")},
           "checks": [r.to_dict() for r in results]}
    atomic_write(out / "results.json", json.dumps(strict_json(doc, fallback=str), indent=1, allow_nan=False))
    atomic_write(out / "report.md", render(results, quick, safety=context.get("safety"),
                                           scales=context.get("scales"), thorough=thorough))


def load_results(path) -> dict:
    """results.json back as a dict (schema checked)."""
    doc = json.loads(Path(path).read_text())
    if not isinstance(doc, dict) or doc.get("schema") != SCHEMA:
        raise InputError(f"{path}: not a ujoint validate results file of schema {SCHEMA}")
    return doc
