"""The cross-validation suite: named checks that run independent models side by side.

Each check runs two or more models (reduced: ``reduced_models``; multibody:
``multibody``) at points derived from the case it is given (:mod:`comparisons.points`: its
own natural frequencies, zones and operating range), computes one metric per model and
decides by :class:`comparisons.verdicts.Verdict` objects: metric, value, reference,
comparison and tolerance as data (the tolerances: :mod:`comparisons.tolerances`). A check
passes when every verdict that counts passes; comparisons with the paper (only for a case
that declares ``reference = ...``) are verdicts that do not count: several of the paper's
numbers are known to be off (docs/errata.md). A check that cannot apply to a case says why
(status ``not applicable``); a run that fails is a model failure, never an agreement.
``quick`` runs a CI-sized subset (rigid models only where the beam is slow).

The parts: :mod:`comparisons.check` (the result and the registry), :mod:`comparisons.checks`
(one module per check), :mod:`comparisons.machines` (the machine of each comparison),
:mod:`comparisons.figures`, :mod:`comparisons.report` and :mod:`comparisons.suite` (the
runner). This module is the public entry point:
``ujoint validate [--quick] [--case C ...] [--only NAME ...] --out DIR`` runs
:func:`run_suite`; report.md and results.json (schema :data:`SCHEMA`, docs/validate.md) are
written atomically after every check, so a killed run keeps what it had finished.
"""

from comparisons.check import ALIASES, CHECKS, Check, CheckResult, check, resolve  # noqa: F401
from comparisons.checks.common import (  # noqa: F401
    BEAM_ELEMENTS,
    PERTURBATION,
    growth_of,
    growth_revolutions,
    growth_run,
    growth_verdict,
    mode_growth,
    mode_verdicts,
    pair_verdict,
    ranked_growth,
)
from comparisons.checks.zone_edge import bisect_edges, floquet_edges  # noqa: F401
from comparisons.machines import about_the_axis, beam_machine, machine  # noqa: F401
from comparisons.report import render  # noqa: F401
from comparisons.suite import SCHEMA, Heartbeat, load_results, plan, run_check, run_suite, write_results  # noqa: F401
