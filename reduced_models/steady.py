"""Periodic steady states of any reduced model, and their branches over a parameter.

The period map of a reduced model over one excitation period pi (in tau = Omega t) is
(:mod:`ujoint.continuation` does the rest):

* a **linear** model (``coefficients``): the exact affine map ``P(x) = Phi x + b`` (one
  integration of the fundamental matrix and of the forced solution); its steady state is
  ``(I - Phi)^-1 b`` and its Jacobian ``Phi`` itself, exact, no differences;
* a **non-linear** model (``rhs``; eqs 19-20, the exact Hooke joint): one integration per
  state (the exact joint's compiled fixed-step map), the Jacobian by central differences.

The parameter is ``nu``, ``gamma`` or a joint angle (``alpha0``/``delta0`` in degrees; the
model is rebuilt for each value by ``factory``). Amplitudes are measured on the orbit over
its period (512 samples per revolution): the bearing-end displacement ``|(U, V)|`` at
Z = 1 (m) and the bearing-end angles gamma, beta (rad), each its largest magnitude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ujoint import continuation as cont
from ujoint.errors import InputError, SolverError
from ujoint.results import Result

from .orbit import batched_period_map
from .response import one_period

PARAMETERS = ("nu", "gamma", "alpha0", "delta0")
MEASURES = ("displacement", "gamma", "beta")  # the first is the branch's amplitude
SAMPLES_PER_REV = 512


# a state's size for the shooting and the arclength: 1 deg of bearing-end angle (every
# reduced model's coordinates are angles or l-scaled displacements)
STATE_SCALE = math.radians(1.0)


def _linear_map(model, nu, gamma, rtol):
    """(Phi, b) of the exact affine period map of a linear model."""
    Phi, p, _ = one_period(model, nu, gamma, rtol, 1e-13)
    return Phi[-1], p[-1]


@dataclass
class _Family:
    """The model at each parameter value, and its period map."""

    model: object
    param: str
    nu: float
    gamma: float
    factory: object = None
    rtol: float = 1e-11
    _cache: dict = field(default_factory=dict)
    _maps: dict = field(default_factory=dict)

    def at(self, p):
        """(model, nu, gamma) at parameter value p."""
        if self.param == "nu":
            return self.model, p, self.gamma
        if self.param == "gamma":
            return self.model, self.nu, p
        key = ("model", p)
        if key not in self._cache:
            case = self.model.case.replace(**{self.param: math.radians(p)})
            self._cache = {key: self.factory(case)}  # one model at a time
        return self._cache[key], self.nu, self.gamma

    def period_map(self, X, p):
        model, nu, gamma = self.at(p)
        if nu <= 0 or gamma < 0:
            raise SolverError(f"the branch left the valid range (nu = {nu:g}, Gamma = {gamma:g})")
        if hasattr(model, "coefficients"):
            # the corrector asks again at the same parameter: keep the last few maps
            key = (id(model), nu, gamma)
            if key not in self._maps:
                if len(self._maps) >= 8:
                    self._maps.pop(next(iter(self._maps)))
                self._maps[key] = _linear_map(model, nu, gamma, self.rtol)
            Phi, b = self._maps[key]
            return X @ Phi.T + b
        return batched_period_map(model, nu, gamma, self.rtol,
                                  f"{model.case.name}, {model.name}")(X)


def amplitudes(model, nu, gamma, x, periods: int = 1) -> dict:
    """Largest |(U, V)| at Z = 1 (m) and |gamma|, |beta| (rad) over ``periods`` periods of
    the orbit from ``x``."""
    from .response import simulate

    # 512 samples per revolution: the largest sample is within 2e-5 of the largest value
    r = simulate(model, nu, gamma, 0.5 * periods, np.asarray(x, dtype=float), rtol=1e-10,
                 stations=(1.0,), samples_per_rev=SAMPLES_PER_REV)
    o = r.outputs
    return {"displacement": float(np.max(np.hypot(o["U@1"], o["V@1"]))),
            "gamma": float(np.max(np.abs(o["gamma"]))), "beta": float(np.max(np.abs(o["beta"])))}


@dataclass
class SteadyStateResult(Result):
    """A periodic steady state: ``state`` at tau = 0 (the model's coordinates), its
    ``amplitudes`` (:data:`MEASURES`), its Floquet multipliers (per period pi, or per
    ``periods`` periods) and the shooting's residual and Newton steps."""

    case: str
    model: str
    nu: float
    gamma: float
    state: np.ndarray
    multipliers: np.ndarray
    amplitudes: dict
    periods: int = 1
    residual: float = 0.0
    newton_steps: int = 0

    @property
    def growth_per_revolution(self) -> np.ndarray:
        return 2.0 * np.log(np.abs(self.multipliers)) / self.periods

    @property
    def stable(self) -> bool:
        return bool(np.max(np.abs(self.multipliers)) < 1.0)

    def _view(self):
        return {"case": self.case, "model": self.model, "nu": self.nu, "gamma": self.gamma,
                "stable": self.stable, "spectral_radius": float(np.max(np.abs(self.multipliers))),
                "amplitudes": self.amplitudes, "periods": self.periods,
                "residual": self.residual, "newton_steps": self.newton_steps}


def steady_state(model, nu: float, gamma: float, x0=None, tol: float = 1e-10,
                 max_newton: int = 20) -> SteadyStateResult:
    """The periodic steady state of ``model`` at (nu, Gamma) (period pi): exact for a
    linear model, by shooting from ``x0`` (default: the undeflected shaft at rest) for a
    non-linear one."""
    if not (math.isfinite(nu) and nu > 0):
        raise InputError(f"nu must be > 0, got {nu!r}")
    if not (math.isfinite(gamma) and gamma >= 0):
        raise InputError(f"gamma must be >= 0, got {gamma!r}")
    n = 2 * model.n_dof
    fam = _Family(model, "nu", nu, gamma)
    if hasattr(model, "coefficients"):
        Phi, b = _linear_map(model, nu, gamma, fam.rtol)
        x = np.linalg.solve(np.eye(n) - Phi, b)
        J, steps = Phi, 0
        residual = float(np.linalg.norm(Phi @ x + b - x) / STATE_SCALE)
    else:
        prob = cont.MapProblem(fam.period_map, n, scale=STATE_SCALE, p_scale=abs(nu))
        x, J, steps = cont.fixed_point(prob, np.zeros(n) if x0 is None else np.asarray(x0, float),
                                       nu, tol=tol, max_newton=max_newton)
        residual = float(np.linalg.norm(prob(x, nu)[0] - x) / STATE_SCALE)
    return SteadyStateResult(case=model.case.name, model=model.name, nu=float(nu),
                             gamma=float(gamma), state=x, multipliers=cont.multipliers(J),
                             amplitudes=amplitudes(model, nu, gamma, x), residual=residual,
                             newton_steps=int(steps))


@dataclass
class BranchResult(Result):
    """A branch of periodic steady states over ``param``: per point its value, state,
    amplitudes and multipliers, and whether it is stable; ``bifurcations``: dicts
    ``{kind, param, displacement, index, multipliers}`` (kind: fold, period-doubling,
    neimark-sacker); ``stop``: why the branch ended; ``periods``: 2 on a doubled branch."""

    case: str
    model: str
    param: str
    nu: float
    gamma: float
    values: np.ndarray
    states: np.ndarray
    amplitude: dict  # measure -> array over the points
    multipliers: np.ndarray  # (points, 2n) complex
    bifurcations: list
    stop: str
    periods: int = 1

    @property
    def stable(self) -> np.ndarray:
        return np.max(np.abs(self.multipliers), axis=1) < 1.0

    def _view(self):
        return {"case": self.case, "model": self.model, "param": self.param, "nu": self.nu,
                "gamma": self.gamma, "points": int(len(self.values)),
                "range": [float(np.min(self.values)), float(np.max(self.values))],
                "peak": self.peak(), "stable_points": int(self.stable.sum()),
                "bifurcations": [{k: v for k, v in b.items() if k != "multipliers"}
                                 for b in self.bifurcations],
                "stop": self.stop, "periods": self.periods}

    def peak(self) -> dict:
        """The largest displacement on the branch and where: at an interior maximum the
        vertex of the parabola through it and its two neighbours (the branch's points are
        a step apart; the vertex is good to the step's cube)."""
        a = np.asarray(self.amplitude["displacement"])
        p = np.asarray(self.values)
        i = int(np.argmax(a))
        where, top = float(p[i]), float(a[i])
        if 0 < i < len(a) - 1 and len({p[i - 1], p[i], p[i + 1]}) == 3:
            c2, c1, c0 = np.polyfit(p[i - 1:i + 2], a[i - 1:i + 2], 2)
            if c2 < 0:
                v = -c1 / (2 * c2)
                if min(p[i - 1], p[i + 1]) <= v <= max(p[i - 1], p[i + 1]):
                    where, top = float(v), float(np.polyval([c2, c1, c0], v))
        return {"param": where, "displacement": top, "stable": bool(self.stable[i])}

    def plot(self, ax=None):
        from .plotting import plot_branch

        return plot_branch(self, ax=ax)


def branch(model, param: str, start: float, end: float, nu: float | None = None,
           gamma: float | None = None, factory=None, ds: float = 0.02, ds_max: float = 2.0,
           max_points: int = 400, max_dp: float = 0.02, x0=None,
           doubled_from: cont.Point | None = None) -> BranchResult:
    """Periodic steady states of ``model`` continued in ``param`` (:data:`PARAMETERS`)
    from ``start`` to ``end``, the other of nu and Gamma held at ``nu`` / ``gamma``; for a
    joint angle (degrees) ``factory(case)`` rebuilds the model. ``doubled_from``: a
    period-doubling point of another branch (:func:`doubled_branch`). Steps: ``ds`` first,
    at most ``ds_max`` (arclength in degrees of state and ranges of the parameter) and at
    most ``max_dp`` (scaled, see ``p_scale`` below) in the parameter."""
    if param not in PARAMETERS:
        raise InputError(f"param must be one of {', '.join(PARAMETERS)}, got {param!r}")
    if param != "nu" and nu is None or param != "gamma" and gamma is None:
        raise InputError(f"a branch in {param} needs the fixed "
                         f"{'nu' if param != 'nu' and nu is None else 'gamma'}")
    if param in ("alpha0", "delta0") and factory is None:
        raise InputError(f"a branch in {param} needs factory(case) to rebuild the model")
    fam = _Family(model, param, nu if nu is not None else start, gamma if gamma is not None else start,
                  factory=factory)
    n = 2 * model.n_dof
    # the parameter's unit of arclength: a fifth of the range in nu (its zones and
    # resonances are narrow), the largest magnitude of the range for Gamma and the angles
    p_scale = max(abs(start), abs(end), 1e-12) if param != "nu" else abs(end - start) / 0.2
    prob = cont.MapProblem(fam.period_map, n, scale=STATE_SCALE, p_scale=p_scale)
    if doubled_from is not None:
        data = cont.switch_branch(prob, doubled_from, end, ds=ds, ds_max=ds_max,
                                  max_points=max_points, max_dp=max_dp)
        periods = 2
    else:
        if x0 is None:
            m0, nu0, g0 = fam.at(start)
            x0 = steady_state(m0, nu0, g0).state
        data = cont.continue_branch(prob, x0, start, end, ds=ds, ds_max=ds_max,
                                    max_points=max_points, max_dp=max_dp)
        periods = 1
    amps = {k: [] for k in MEASURES}
    for i, pt in enumerate(data.points):
        m, nu_p, g_p = fam.at(pt.p)
        try:
            a = amplitudes(m, nu_p, g_p, pt.x, periods)
        except SolverError as exc:  # the orbit leaves the model's domain: the branch ends
            if i == 0:
                raise
            data.points = data.points[:i]
            data.bifurcations = [b for b in data.bifurcations if b.index < i - 1]
            data.stop = f"the orbit at {param} = {pt.p:.6g} leaves the model's domain ({exc})"
            break
        for k in MEASURES:
            amps[k].append(a[k])
    bifs = []
    for b in data.bifurcations:
        m, nu_p, g_p = fam.at(b.point.p)
        bifs.append({"kind": b.kind, "param": float(b.point.p), "index": int(b.index),
                     "displacement": amplitudes(m, nu_p, g_p, b.point.x, periods)["displacement"],
                     "multipliers": b.point.multipliers, "state": b.point.x})
    return BranchResult(case=model.case.name, model=model.name, param=param,
                        nu=float(fam.nu), gamma=float(fam.gamma),
                        values=np.array([p.p for p in data.points]),
                        states=np.array([p.x for p in data.points]),
                        amplitude={k: np.array(v) for k, v in amps.items()},
                        multipliers=np.array([p.multipliers for p in data.points]),
                        bifurcations=bifs, stop=data.stop, periods=periods)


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
