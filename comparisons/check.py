"""A check and its result: the registry of named checks (:data:`CHECKS`, filled by
:mod:`comparisons.checks`), :class:`CheckResult` with its status, and the lookups the
runner and the report share."""

from __future__ import annotations

from dataclasses import dataclass, field

from comparisons import verdicts as V
from comparisons.points import NotApplicable
from ujoint.cases import Case
from ujoint.errors import InputError
from ujoint.models import DRIVELINE, JOINT


@dataclass
class CheckResult:
    """One check on one case. ``status``: pass, fail (a verdict failed), not applicable
    (``reason`` says why) or error (the check could not run; ``reason``)."""

    name: str
    case: str
    models: list
    metrics: dict  # model label -> value (or dict of values), for the record
    tolerance: str
    verdicts: list = field(default_factory=list)  # of comparisons.verdicts.Verdict
    status: str = ""
    reason: str = ""
    figure: str | None = None
    summary: str = ""
    details: dict = field(default_factory=dict)
    seconds: float = 0.0
    work: dict = field(default_factory=dict)  # the check's sweeps: chunks, from cache, backend
    reference: str | None = None  # the case's ``reference`` (one of the paper's machines)
    # the machines its comparisons ran: group -> machine() (each group one idealization)
    machines: dict = field(default_factory=dict)
    not_run: list = field(default_factory=list)  # (row, why): comparisons refused, with why

    def __post_init__(self):
        if not self.status:
            counted = [v for v in self.verdicts if v.counts]
            self.status = "pass" if counted and all(v.passed for v in counted) else "fail"
            if not counted and not self.reason:
                self.reason = "no verdict was made"

    @property
    def passed(self) -> bool:
        return self.status == "pass"

    @property
    def failed(self) -> bool:
        return self.status in ("fail", "error")

    @property
    def paper_verdicts(self) -> list:
        return [v for v in self.verdicts if not v.counts and not v.beside]

    @property
    def beside_verdicts(self) -> list:
        return [v for v in self.verdicts if v.beside]

    @property
    def paper_agrees(self):
        pv = self.paper_verdicts
        return None if not pv else all(v.passed for v in pv)

    def key_figure(self) -> str:
        w = V.worst(self.verdicts)
        return self.reason if w is None else w.describe()

    def to_dict(self) -> dict:
        return {"name": self.name, "case": self.case, "reference": self.reference,
                "status": self.status,
                "reason": self.reason, "models": self.models, "tolerance": self.tolerance,
                "verdicts": [v.to_dict() for v in self.verdicts if v.counts],
                "paper": [v.to_dict() for v in self.paper_verdicts],
                "beside": [v.to_dict() for v in self.beside_verdicts],
                "paper_agrees": self.paper_agrees, "key_figure": self.key_figure(),
                "metrics": self.metrics, "details": self.details, "figure": self.figure,
                "summary": self.summary, "seconds": self.seconds, "work": self.work,
                "machines": self.machines, "not_run": [list(x) for x in self.not_run]}


@dataclass(frozen=True)
class Check:
    name: str
    run: object  # (case, out, quick, thorough) -> CheckResult
    applies: object = None  # (case) -> None, raises NotApplicable(reason) when it cannot apply
    machine: str = JOINT  # what it checks: a single-joint case or a driveline (ujoint.models)
    # minutes where the others take seconds (on the built-in cases): validate starts these
    # first in its lanes, so that the short ones fill the other lanes beside them
    long: bool = False

    @property
    def doc(self) -> str:
        return self.run.__doc__ or ""


CHECKS: dict = {}
# former names still accepted by --only
ALIASES = {"fig15": "nonlinear"}


def check(name, applies=None, machine=JOINT, long=False):
    """Register a check of a ``machine`` (:data:`ujoint.models.JOINT` or ``DRIVELINE``);
    ``applies(case)`` raises NotApplicable when it cannot apply; ``long``: see
    :attr:`Check.long`."""
    def deco(fn):
        CHECKS[name] = Check(name, fn, applies, machine, long)
        return fn
    return deco


def machine_of(case) -> str:
    """What a case is: a driveline (:class:`ujoint.driveline_case.Driveline`) or a
    single-joint case."""
    from ujoint.driveline_case import Driveline

    return DRIVELINE if isinstance(case, Driveline) else JOINT


def checks_for(case) -> list[str]:
    """The checks a case's machine derives: a driveline's or a single joint's."""
    m = machine_of(case)
    return [n for n, c in CHECKS.items() if c.machine == m]

def resolve(name: str) -> str:
    name = ALIASES.get(name, name)
    if name not in CHECKS:
        raise InputError(f"--only: unknown check {name!r}; choose from {', '.join(CHECKS)}")
    return name


def applicability(name: str, case: Case) -> str | None:
    """None when the check applies to the case, else the reason it cannot."""
    chk = CHECKS[resolve(name)]
    if chk.machine != machine_of(case):
        return ("a check of a driveline; the case is a single joint" if chk.machine == DRIVELINE
                else "a check of a single-joint case; the case is a driveline")
    if chk.applies is None:
        return None
    try:
        chk.applies(case)
    except NotApplicable as exc:
        return str(exc)
    return None


def not_applicable(name: str, case: Case, reason: str) -> CheckResult:
    return CheckResult(name=name, case=case.name, models=[], metrics={}, tolerance="-",
                       status="not applicable", reason=reason)
