"""Periodic steady states of any reduced model, and their branches over a parameter.

The period map of a reduced model over one excitation period pi (in tau = Omega t) is
(:mod:`ujoint.continuation` does the rest):

* a **linear** model (``coefficients``): the exact affine map ``P(x) = Phi x + b`` (one
  integration of the fundamental matrix and of the forced solution); its steady state is
  ``(I - Phi)^-1 b`` and its Jacobian ``Phi`` itself, exact, no differences;
* a **non-linear** model (``rhs``; eqs 19-20, the exact Hooke joint): one integration per
  state (a compiled fixed-step map for eqs 19-20 with the exact speed ratio and for the
  exact joint, else DOP853), the Jacobian by central differences.

The parameter is ``nu``, ``gamma`` or a joint angle (``alpha0``/``delta0`` in degrees; the
model is rebuilt for each value by ``factory``). Amplitudes (:data:`ujoint.steady.MEASURES`)
are measured on the orbit over its period, 512 samples per revolution. The shooting, the
branch and the results are :mod:`ujoint.steady`'s, shared with the multibody models.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ujoint import continuation as cont
from ujoint import steady as core
from ujoint.errors import InputError
from ujoint.steady import MEASURES, PARAMETERS, BranchResult, SteadyStateResult  # noqa: F401

from .orbit import batched_period_map
from .response import one_period, simulate

SAMPLES_PER_REV = 512


# a state's size for the shooting and the arclength: 1 deg of bearing-end angle (every
# reduced model's coordinates are angles or l-scaled displacements)
STATE_SCALE = math.radians(1.0)


def _linear_map(model, nu, gamma, rtol):
    """(Phi, b) of the exact affine period map of a linear model."""
    Phi, p, _ = one_period(model, nu, gamma, rtol, 1e-13)
    return Phi[-1], p[-1]


@dataclass
class ReducedFamily(core.Family):
    """A reduced model's period map: exact affine for a linear model, integrated for a
    non-linear one."""

    rtol: float = 1e-11
    _maps: dict = field(default_factory=dict, repr=False)

    def __post_init__(self):
        self.n = 2 * self.model.n_dof
        self.scale = STATE_SCALE

    def _affine(self, p):
        model, nu, gamma = self.at(p)
        # the corrector asks again at the same parameter: keep the last few maps
        key = (id(model), nu, gamma)
        if key not in self._maps:
            if len(self._maps) >= 8:
                self._maps.pop(next(iter(self._maps)))
            self._maps[key] = _linear_map(model, nu, gamma, self.rtol)
        return self._maps[key]

    def period_map(self, X, p):
        """The map over ``periods`` periods."""
        model, nu, gamma = self.at(p)
        if hasattr(model, "coefficients"):
            Phi, b = self._affine(p)
            one = lambda Y: Y @ Phi.T + b  # noqa: E731
        else:
            one = batched_period_map(model, nu, gamma, self.rtol,
                                     f"{model.case.name}, {model.name}")
        for _ in range(self.periods):
            X = one(X)
        return X

    def exact(self, p):
        if not hasattr(self.at(p)[0], "coefficients") or self.periods != 1:
            return None
        Phi, b = self._affine(p)
        return np.linalg.solve(np.eye(self.n) - Phi, b), Phi

    def amplitudes(self, p, x):
        model, nu, gamma = self.at(p)
        return amplitudes(model, nu, gamma, x, self.periods)


def _measures(r, on=slice(None)) -> dict:
    """:data:`ujoint.steady.MEASURES` of a response over its samples ``on``."""
    o = r.outputs
    return {"displacement": float(np.max(np.hypot(o["U@1"], o["V@1"])[on])),
            "gamma": float(np.max(np.abs(o["gamma"])[on])),
            "beta": float(np.max(np.abs(o["beta"])[on]))}


def amplitudes(model, nu, gamma, x, periods: int = 1) -> dict:
    """Largest |(U, V)| at Z = 1 (m) and |gamma|, |beta| (rad) over ``periods`` periods of
    the orbit from ``x``."""
    # 512 samples per revolution: the largest sample is within 2e-5 of the largest value
    r = simulate(model, nu, gamma, 0.5 * periods, np.asarray(x, dtype=float), rtol=1e-10,
                 stations=(1.0,), samples_per_rev=SAMPLES_PER_REV)
    return _measures(r)


def replay(model, nu: float, gamma: float, x, periods: int = 4) -> dict:
    """A time response from the steady state's start ``x`` over ``periods`` periods at the
    model's default tolerance (the map's is 1e-11): the amplitudes of its last period. On a
    true periodic orbit they are the orbit's."""
    r = simulate(model, nu, gamma, 0.5 * periods, np.asarray(x, dtype=float), stations=(1.0,),
                 samples_per_rev=SAMPLES_PER_REV)
    tau = np.asarray(r.tau)
    return _measures(r, tau >= tau[-1] - math.pi - 1e-9)


def steady_state(model, nu: float, gamma: float, x0=None, tol: float = 1e-10,
                 max_newton: int = 20) -> SteadyStateResult:
    """The periodic steady state of ``model`` at (nu, Gamma) (period pi): exact for a
    linear model, by shooting from ``x0`` (default: the undeflected shaft at rest) for a
    non-linear one."""
    core.check_point(nu, gamma)
    return core.solve(ReducedFamily(model, "nu", nu, gamma), nu, x0=x0, tol=tol,
                      max_newton=max_newton)


def branch(model, param: str, start: float, end: float, nu: float | None = None,
           gamma: float | None = None, factory=None, ds: float = 0.02, ds_max: float = 2.0,
           max_points: int = 400, max_dp: float = 0.02, x0=None,
           doubled_from: cont.Point | None = None, max_angle: float = 0.15) -> BranchResult:
    """Periodic steady states of ``model`` continued in ``param`` (:data:`PARAMETERS`)
    from ``start`` to ``end``, the other of nu and Gamma held at ``nu`` / ``gamma``; for a
    joint angle (degrees) ``factory(case)`` rebuilds the model. ``doubled_from``: a
    period-doubling point of another branch (:func:`doubled_branch`). Steps: ``ds`` first,
    at most ``ds_max`` (arclength in degrees of state and ranges of the parameter) and at
    most ``max_dp`` (scaled, :func:`ujoint.steady.p_scale`) in the parameter, the tangent
    turning by at most ``max_angle`` (rad) per step."""
    core.check_branch_arguments(param, nu, gamma, factory)
    fam = ReducedFamily(model, param, nu if nu is not None else start,
                        gamma if gamma is not None else start, factory=factory)
    return core.trace(fam, start, end, ds=ds, ds_max=ds_max, max_points=max_points,
                      max_dp=max_dp, x0=x0, doubled_from=doubled_from, max_angle=max_angle)


def doubled_branch(model, result: BranchResult, index: int, end: float, **options) -> BranchResult:
    """The period-2 branch from the ``index``-th bifurcation of ``result`` (a period
    doubling), continued to ``end``."""
    from ujoint.options import check, keywords

    check("doubled_branch", options, keywords(branch) - {"doubled_from", "nu", "gamma", "x0"})
    b = result.bifurcations[index]
    if b["kind"] != "period-doubling":
        raise InputError(f"bifurcation {index} is a {b['kind']}, not a period doubling")
    pt = cont.Point(b["param"], np.asarray(b["state"]), np.asarray(b["multipliers"]),
                    np.zeros(len(b["state"]) + 1))
    return branch(model, result.param, b["param"], end, nu=result.nu, gamma=result.gamma,
                  doubled_from=pt, **options)


def attractor(model, nu: float, gamma: float, response, tol: float = 1e-10):
    """What the time ``response`` of ``model`` at (nu, Gamma) (a
    :class:`reduced_models.response.ResponseResult`) settles to
    (:func:`ujoint.steady.find_attractor`): its section, the states at tau = k pi, from
    its last 40 periods."""
    tau = np.asarray(response.tau)
    X = np.asarray(response.x)
    k = np.arange(int(np.floor(tau[-1] / math.pi + 1e-9)), -1, -1)[:40][::-1]
    idx = [int(np.argmin(np.abs(tau - j * math.pi))) for j in k]
    if any(abs(tau[i] - j * math.pi) > 1e-9 * max(1.0, tau[-1]) for i, j in zip(idx, k)):
        raise InputError("attractor: the response has no samples at tau = k pi (give it an even "
                         "number of samples per revolution)")
    return core.find_attractor(lambda p: ReducedFamily(model, "nu", nu, gamma, periods=p),
                               X[:, idx].T, tol=tol)
