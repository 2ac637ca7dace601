"""Growth per mode pair of Exudyn beam runs, through the sweep interface.

One :class:`PairRun` is a beam run set up so that every mode pair can be measured
(:mod:`multibody.modal`): a small rigid tilt starts the bearing pair, a velocity kick along
the at-rest shapes starts the bending pairs, every integration step is sampled (a slower
output rate aliases the higher modes into the bearing band), the step is ``factor`` times the
model's default (4x resolves the second bending pair: at 1x generalized-alpha damps it by
~0.45 /s at nu = 0.02, benchmarks/beam_torque_flutter.py), and the torque ramps in over
``ramp_seconds`` whatever the speed. The worker returns only the fitted rates, so the
cache holds a few numbers per run instead of the node histories.

The bearing pair is measured by its one-period map (``split``,
:func:`multibody.modal.pair_period_map`, key ``(order, "map")``): its x and y modes are far
apart (unequal springs), and in a parametric zone one grows while the other decays, so the
pair's energy is dominated for a long time by the higher mode (energy ~ omega^2), which
biases an energy fit low (measured in zone I at Gamma = 0.0002: 0.073 /s against the map's
and Floquet's 0.19 /s); the map gives the pair's multipliers themselves. The bending pairs
(nearly degenerate) are fitted by their modal energy and keyed by their order.

The measurement resolves a rate to about ``0.1 / window`` (1/s): over a window of T
seconds a rate error d changes the pair's amplitude by ``e^(d T)``, and the leakage between
pairs and the filter's transient move it by some per cent (:func:`resolution`).
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass

from multibody import integrator
from multibody.modal import lateral_modes, pair_period_map, run_growth
from multibody.model import ExudynModel
from multibody.simulate import default_settings
from multibody.simulate import simulate as simulate_multibody
from ujoint import sweep
from ujoint.errors import SolverError

from .runs import Failed

SETTLE = 0.5  # s after the ramp before the fit window opens


@dataclass(frozen=True)
class PairRun:
    """One beam run measured per pair (see the module docstring)."""

    model: ExudynModel
    nu: float
    gamma: float
    seconds: float = 8.0
    factor: int = 4
    ramp_seconds: float = 2.2
    tilt: float = 1e-6  # rad, both planes: the bearing pair
    kick: float = 1e-8  # m, each bending pair in ``pairs``
    pairs: tuple = (0, 1, 2)
    split: tuple = (0,)  # pairs measured by their period map (the bearing pair)


def resolution(run: PairRun) -> float:
    """Smallest rate difference (1/s) the run's fit window can resolve."""
    return 0.1 / (run.seconds - run.ramp_seconds - SETTLE)


def measure(run: PairRun):
    """{order: PairGrowth} of one run, or :class:`Failed` if the run stopped."""
    case = run.model.case
    Omega = run.nu * case.omega0
    t_rev = 2.0 * math.pi / Omega
    model = copy.copy(run.model)  # the same machine, with the ramp set in seconds
    model.ramp_revolutions = run.ramp_seconds / t_rev
    modes = lateral_modes(model)
    steps = run.factor * default_settings(model, run.nu).steps_per_rev
    # the integrator's damping of the measured pairs below 5 % of their physical damping
    # (multibody.integrator), so that no measured rate is the integrator's
    from types import SimpleNamespace

    import numpy as np

    sel = np.concatenate([modes.pair(k) for k in run.pairs])
    measured = SimpleNamespace(modes=SimpleNamespace(u=modes.u[sel], v=modes.v[sel],
                                                     modal_mass=modes.modal_mass[sel]),
                               omega=modes.omega[sel])
    rho, steps, estimate = integrator.bounded(measured, case, Omega, steps)
    settings = default_settings(model, run.nu, steps_per_rev=steps, samples_per_rev=steps,
                                spectral_radius=rho)
    kick = modes.kick({("pair", k): run.kick for k in run.pairs if k > 0})
    try:
        r = simulate_multibody(model, run.nu, run.gamma, run.seconds / t_rev,
                               initial=(run.tilt, run.tilt), settings=settings,
                               record_nodes=True, initial_velocity=kick)
    except SolverError as exc:
        return Failed(str(exc))
    joint = [k for k in run.pairs if k not in run.split]
    out = dict(run_growth(modes, r, model, settle=SETTLE, orders=joint)) if joint else {}
    for k in run.pairs:
        if k in run.split:
            out[(k, "map")] = pair_period_map(modes, r, model, k, settle=SETTLE)
    out["integrator"] = estimate
    return out


def _chunk(runs):
    return [measure(r) for r in runs]


def measure_all(runs, label="pair growth") -> list:
    """:func:`measure` of every run, in order (parallel and cached)."""
    return sweep.map(_chunk, list(runs), chunk=1, label=label)
