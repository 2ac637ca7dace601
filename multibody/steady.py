"""Periodic steady states of the multibody machine, and their branches in nu or Gamma.

The period map is :mod:`.floquet`'s: runs from the steady rotation plus a start ``x``
(coefficients of the at-rest lateral basis, m), the state ``z = (q, qdot / omega)`` read at
``t_s = 1/8`` revolution and ``periods`` periods ``pi / Omega`` later. The solver closes
the start onto the joints' constraints, so the state at ``t_s`` is measured, not set: the
map is a two-point one (:class:`ujoint.continuation.MapProblem`), ``G(x) = z(t_s + T) -
z(t_s)``, its multipliers the eigenvalues of ``Y X^-1``. Shooting, continuation, folds and
Neimark-Sacker points are :mod:`ujoint.steady`'s, as for the reduced models.

Held over a branch so that the map is smooth in the parameter: the basis (the model's
at-rest modes) and the step settings (:func:`.floquet.floquet_settings` at the end of the
range that needs more steps). A joint angle is not a parameter here: the basis belongs to
one geometry. Branch switching at a period doubling needs ``P o P``, which a measured map
cannot compose; a period-2 orbit is instead a fixed point of the map over two periods
(``periods=2``).

State scale: 1 deg of bearing-end angle, ``l * pi / 180`` (m), as in the reduced models;
difference step ``h``: :data:`.floquet.DEFAULT_PERTURBATION` of the length. The runs'
Newton tolerance limits the residual: the default ``tol`` is 1e-8 of the scale.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ujoint import continuation as cont
from ujoint import steady as core
from ujoint.errors import InputError
from ujoint.steady import BranchResult, SteadyStateResult

from . import floquet as fl
from .model import ExudynModel

AMPLITUDE_SAMPLES_PER_REV = 64
TOL = 1e-8  # of the state scale: the runs' Newton noise is about 1e-10 of it (measured)
MAX_STEP = 2.0  # longest shooting step from a far start, in state scales (2 deg)


def _peak(y):
    """Largest sample of a periodic series, refined by the parabola through it and its
    neighbours (64 samples per revolution: the refined peak is within 1e-5 of the true)."""
    y = np.asarray(y, dtype=float)
    i = int(np.argmax(y))
    a, b, c = y[i - 1], y[i], y[(i + 1) % len(y)]
    d = a - 2 * b + c
    return float(b - (a - c) ** 2 / (8 * d)) if d < 0 else float(b)


def _amplitudes(run, on) -> dict:
    """:data:`ujoint.steady.MEASURES` over the samples ``on`` (one orbit) of ``run``."""
    o = run.outputs
    return {"displacement": _peak(np.hypot(o["U@1"], o["V@1"])[on]),
            "gamma": _peak(np.abs(o["gamma"])[on]), "beta": _peak(np.abs(o["beta"])[on])}


@dataclass
class MultibodyFamily(core.Family):
    """The multibody machine's two-point period map at each nu or Gamma."""

    n_modes: int | None = None
    settings: object = None
    basis: object = None

    def __post_init__(self):
        if self.param not in ("nu", "gamma"):
            raise InputError(f"param: a multibody branch runs in nu or gamma (the basis belongs "
                             f"to one joint geometry), got {self.param!r}")
        self.model = fl.loaded(self.model)
        self.basis = self.basis or fl.lateral_basis(self.model, self.n_modes)
        self.n = 2 * self.basis.size
        self.scale = self.model.case.length * math.radians(1.0)
        self.h = fl.DEFAULT_PERTURBATION * self.model.case.length / self.scale
        self.two_point = True
        # every map is a run whose Newton tolerance is far above h^2: forward differences,
        # n + 1 runs per Jacobian instead of 2 n + 1 (multipliers measured against central
        # ones in tests/test_steady_multibody.py)
        self.difference = "forward"

    def hold_settings(self, *values):
        """Step settings for the whole branch: those of the parameter value (of ``values``)
        that needs the most steps per revolution."""
        best = None
        for p in values:
            _, nu, _ = self.at(p)
            st = fl.floquet_settings(self.model, nu, self.basis)
            if best is None or st.steps_per_rev > best.steps_per_rev:
                best = st
        self.settings = type(best)(**{**best.__dict__, "samples_per_rev": fl.SAMPLES_PER_REV})

    @property
    def t_end(self):
        return fl.T_S + 0.5 * self.periods

    def period_map(self, X, p):
        model, nu, gamma = self.at(p)
        res = fl.run_starts(model, self.basis, nu, gamma, self.settings, list(X), t_end=self.t_end)
        return np.array([np.concatenate([z0, z1]) for z0, z1, _ in res])

    def amplitudes(self, p, x):
        model, nu, gamma = self.at(p)
        st = type(self.settings)(**{**self.settings.__dict__,
                                     "samples_per_rev": AMPLITUDE_SAMPLES_PER_REV})
        run = fl.start_run(model, self.basis, nu, gamma, st, x, self.t_end)
        rev = run.revolutions
        on = (rev >= fl.T_S - 1e-9) & (rev < self.t_end - 1e-9)  # one orbit, each sample once
        return _amplitudes(run, on)


def _family(model, param, nu, gamma, periods, n_modes, ends, basis=None):
    if not isinstance(periods, (int, np.integer)) or isinstance(periods, bool) or periods < 1:
        raise InputError(f"periods must be an integer >= 1, got {periods!r}")
    fam = MultibodyFamily(model, param, nu, gamma, periods=int(periods), n_modes=n_modes,
                          basis=basis)
    fam.hold_settings(*ends)
    return fam


def steady_state(model: ExudynModel, nu: float, gamma: float, x0=None, periods: int = 1,
                 tol: float = TOL, n_modes: int | None = None) -> SteadyStateResult:
    """The periodic steady state of the multibody ``model`` at (nu, Gamma), of ``periods``
    periods ``pi / Omega``, by shooting from ``x0`` (start coefficients; default the steady
    rotation), steps longer than 2 deg shortened; its multipliers (over ``periods``
    periods) and amplitudes. ``state`` is the start (basis coefficients, m)."""
    core.check_point(nu, gamma)
    fam = _family(model, "nu", nu, gamma, periods, n_modes, (nu,))
    return core.solve(fam, nu, x0=x0, tol=tol, max_step=MAX_STEP)


def branch(model: ExudynModel, param: str, start: float, end: float, nu: float | None = None,
           gamma: float | None = None, factory=None, ds: float = 0.02, ds_max: float = 2.0,
           max_points: int = 400, max_dp: float = 0.02, x0=None, periods: int = 1,
           n_modes: int | None = None, tol: float = TOL, max_angle: float = 0.15) -> BranchResult:
    """Periodic steady states of the multibody ``model`` continued in ``param`` (nu or
    gamma) from ``start`` to ``end`` (the reduced models' :func:`reduced_models.steady.branch`
    and its step options; ``factory`` is not used: a joint angle is not a parameter here)."""
    core.check_branch_arguments(param, nu, gamma, factory)
    fam = _family(model, param, nu if nu is not None else start,
                  gamma if gamma is not None else start, periods, n_modes, (start, end))
    if x0 is None:
        x0 = core.solve(fam, start, tol=tol, max_step=MAX_STEP).state
    return core.trace(fam, start, end, ds=ds, ds_max=ds_max, max_points=max_points,
                      max_dp=max_dp, x0=x0, tol=tol, max_angle=max_angle)


def replay(model: ExudynModel, nu: float, gamma: float, x, periods: int = 4,
           orbit_periods: int = 1, n_modes: int | None = None) -> dict:
    """A time response from the steady state's start ``x`` over ``periods`` periods at
    half the map's steps per revolution (:func:`.floquet.floquet_settings`, at least 64):
    the amplitudes of its last ``orbit_periods`` periods. On a true periodic orbit they are
    the orbit's, to the coarser step's error."""
    m = fl.loaded(model)
    basis = fl.lateral_basis(m, n_modes)
    st = fl.floquet_settings(m, nu, basis).halved(samples_per_rev=AMPLITUDE_SAMPLES_PER_REV)
    t_end = fl.T_S + 0.5 * periods
    run = fl.start_run(m, basis, nu, gamma, st, x, t_end)
    rev = run.revolutions
    on = rev >= t_end - 0.5 * orbit_periods - 1e-9
    return {**_amplitudes(run, on), "steps_per_rev": st.steps_per_rev}


def lift(model: ExudynModel, nu: float, gamma: float, z_target, n_modes: int | None = None,
         tol: float = 1e-9, max_newton: int = 8, basis=None) -> np.ndarray:
    """The start ``x`` (basis coefficients at t = 0) whose run passes through the state
    ``z_target`` at ``t_s`` (``z = (q, qdot / omega)``, :meth:`.floquet.Basis.state`, e.g.
    read from a long time response at ``t_s`` plus whole periods): the fixed point of
    ``x -> x - (z(t_s; x) - z_target)``, shot for by
    :func:`ujoint.continuation.fixed_point` (runs of 1/8 revolution)."""
    fam = _family(model, "nu", nu, gamma, 1, n_modes, (nu,), basis)
    z_target = np.asarray(z_target, dtype=float)

    def shifted(X, p):
        z0 = np.array([r[0] for r in fl.run_starts(fam.model, fam.basis, nu, gamma,
                                                   fam.settings, list(X), t_end=fl.T_S)])
        return X - (z0 - z_target)

    prob = cont.MapProblem(shifted, fam.n, scale=fam.scale, h=fam.h)
    # the residual is judged against the target's size (or one state scale)
    size = max(1.0, float(np.linalg.norm(z_target)) / fam.scale)
    return cont.fixed_point(prob, np.zeros(fam.n), nu, tol=tol * size, max_newton=max_newton)[0]


def section(model: ExudynModel, run, n_modes: int | None = None, periods: int = 1,
            basis=None) -> np.ndarray:
    """The states ``z`` of a time response ``run`` at ``t_s`` plus every ``periods``
    periods (its Poincare section, rows in time order)."""
    basis = basis or fl.lateral_basis(fl.loaded(model), n_modes)
    rev = np.asarray(run.revolutions)
    out = []
    k = 0
    while True:
        t = fl.T_S + 0.5 * periods * k
        if t > rev[-1] + 1e-9:
            break
        i = int(np.argmin(np.abs(rev - t)))
        if abs(rev[i] - t) <= 1e-6:
            out.append(basis.state(run, i)[0])
        k += 1
    return np.array(out)


def attractor(model: ExudynModel, nu: float, gamma: float, response, n_modes: int | None = None,
              tol: float = TOL):
    """What the multibody time ``response`` at (nu, Gamma) settles to
    (:func:`ujoint.steady.find_attractor`): its section (:func:`section`, the last 40
    periods), each candidate's start found by :func:`lift`, shooting steps of at most 2 deg."""
    basis = fl.lateral_basis(fl.loaded(model), n_modes)  # one eigenproblem for every use
    sec = section(model, response, n_modes, basis=basis)[-40:]
    return core.find_attractor(
        lambda k: _family(model, "nu", nu, gamma, k, n_modes, (nu,), basis), sec,
        start_of=lambda fam, z: lift(model, nu, gamma, z, n_modes, basis=basis), tol=tol,
        max_step=MAX_STEP)
