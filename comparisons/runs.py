"""Batches of time responses from any model, through the sweep interface.

A :class:`Run` names a model (any registered one), the operating point and the start; a
list of them is integrated by :func:`simulate_all` in parallel and cached like every other
sweep (:mod:`ujoint.sweep`), one run per chunk. The comparisons describe their runs first
and read the results after, so the slow Exudyn runs of a check share the cores.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from multibody.simulate import StepSettings
from ujoint import models, sweep
from ujoint.errors import SolverError


@dataclass(frozen=True)
class Run:
    """One time response. ``start``: the bearing-end angles (gamma0, beta0, rad) at rest,
    mapped to the model's own start by its registry row; None starts at rest on the axis.
    ``settings``: the multibody step settings (None: the model's defaults).
    ``allow_failure``: a :class:`SolverError` (e.g. a response that outgrew the model's
    sanity bound) becomes a :class:`Failed` result instead of stopping the batch.
    ``max_deflection``: the multibody run's sanity bound on the bearing-end displacement
    (m; None: the model's default, l / 2; the reduced models have no such bound)."""

    model: object
    nu: float
    gamma: float
    revolutions: float
    start: tuple | None = None
    settings: StepSettings | None = None
    allow_failure: bool = False
    max_deflection: float | None = None


@dataclass(frozen=True)
class Failed:
    """A run that stopped with a solver error (only with ``allow_failure``)."""

    message: str


def simulate_run(run: Run):
    spec = models.spec_of(run.model)
    simulate = spec.analysis("simulate")
    start = None if run.start is None else spec.start_state(run.model, *run.start)
    try:
        if spec.multibody:
            return simulate(run.model, run.nu, run.gamma, run.revolutions,
                            initial=start or (0.0, 0.0), settings=run.settings,
                            max_deflection=run.max_deflection)
        if run.settings is not None:
            raise ValueError(f"Run: step settings are the multibody family's; {spec.name} "
                             "is a reduced model")
        x0 = None if start is None else np.asarray(start, dtype=float)
        return simulate(run.model, run.nu, run.gamma, run.revolutions, x0)
    except SolverError as exc:
        if run.allow_failure:
            return Failed(str(exc))
        raise


def _chunk(runs):
    return [simulate_run(r) for r in runs]


def simulate_all(runs, label="responses") -> list:
    """Results of ``runs`` in order (parallel and cached, see :mod:`ujoint.sweep`)."""
    return sweep.map(_chunk, list(runs), chunk=1, label=label)
