"""Batches of time responses from any model, through the sweep interface.

A :class:`Run` names a model (reduced or multibody), the operating point and the start; a
list of them is integrated by :func:`simulate_all` in parallel and cached like every other
sweep (:mod:`ujoint.sweep`), one run per chunk. The comparisons describe their runs first
and read the results after, so the slow Exudyn runs of a check share the cores.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from multibody.model import ExudynModel
from multibody.simulate import StepSettings
from multibody.simulate import simulate as simulate_multibody
from reduced_models.response import simulate as simulate_reduced
from ujoint import sweep
from ujoint.errors import SolverError


@dataclass(frozen=True)
class Run:
    """One time response. ``start``: the initial state vector of a reduced model, or the
    bearing-end angles (gamma0, beta0) of a multibody model; None starts at rest.
    ``settings``: the multibody step settings (None: the model's defaults).
    ``allow_failure``: a :class:`SolverError` (e.g. a response that outgrew the model's
    sanity bound) becomes a :class:`Failed` result instead of stopping the batch.
    ``max_deflection``: the multibody run's sanity bound on the bearing-end displacement
    (m; None: the model's default, l / 2)."""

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
    try:
        if isinstance(run.model, ExudynModel):
            return simulate_multibody(run.model, run.nu, run.gamma, run.revolutions,
                                      initial=run.start or (0.0, 0.0), settings=run.settings,
                                      max_deflection=run.max_deflection)
        x0 = None if run.start is None else np.asarray(run.start, dtype=float)
        return simulate_reduced(run.model, run.nu, run.gamma, run.revolutions, x0)
    except SolverError as exc:
        if run.allow_failure:
            return Failed(str(exc))
        raise


def _chunk(runs):
    return [simulate_run(r) for r in runs]


def simulate_all(runs, label="responses") -> list:
    """Results of ``runs`` in order (parallel and cached, see :mod:`ujoint.sweep`)."""
    return sweep.map(_chunk, list(runs), chunk=1, label=label)
