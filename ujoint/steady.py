"""Periodic steady states and their branches, for any model that gives its period map.

A model family (reduced or multibody) supplies a :class:`Family`: the model at each value
of the continued parameter, its period map on a batch of states (a
:class:`ujoint.continuation.MapProblem`, one-point or two-point) and the amplitudes of the
orbit from a state. Everything else is here, once: the shooting for one steady state
(:func:`solve`), the branch with its bifurcations (:func:`trace`), and the results
(:class:`SteadyStateResult`, :class:`BranchResult`) that plot, save and load back.

Amplitude measures (:data:`MEASURES`), each the largest magnitude over the orbit's period:
the bearing-end displacement ``|(U, V)|`` at Z = 1 (m) and the bearing-end angles gamma,
beta (rad). The first is the branch's amplitude.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from . import continuation as cont
from .errors import InputError, SolverError
from .results import Result

PARAMETERS = ("nu", "gamma", "alpha0", "delta0")
MEASURES = ("displacement", "gamma", "beta")


def p_scale(param: str, start: float, end: float) -> float:
    """The parameter's unit of arclength: a fifth of the range in nu (its zones and
    resonances are narrow), the largest magnitude of the range for Gamma and the angles."""
    if param == "nu":
        return abs(end - start) / 0.2
    return max(abs(start), abs(end), 1e-12)


def check_branch_arguments(param, nu, gamma, factory):
    if param not in PARAMETERS:
        raise InputError(f"param must be one of {', '.join(PARAMETERS)}, got {param!r}")
    if param != "nu" and nu is None or param != "gamma" and gamma is None:
        raise InputError(f"a branch in {param} needs the fixed "
                         f"{'nu' if param != 'nu' and nu is None else 'gamma'}")
    if param in ("alpha0", "delta0") and factory is None:
        raise InputError(f"a branch in {param} needs factory(case) to rebuild the model")


def check_point(nu, gamma):
    if not (math.isfinite(nu) and nu > 0):
        raise InputError(f"nu must be > 0, got {nu!r}")
    if not (math.isfinite(gamma) and gamma >= 0):
        raise InputError(f"gamma must be >= 0, got {gamma!r}")


@dataclass
class Family:
    """One model over a continued parameter: ``param`` (:data:`PARAMETERS`) with the other
    of nu and Gamma held; for a joint angle (degrees) ``factory(case)`` rebuilds the model.
    A subclass gives the state size ``n``, its ``scale`` and difference step ``h`` (of
    ``scale``), ``two_point`` when its map measures the start, and implements
    :meth:`period_map` and :meth:`amplitudes`."""

    model: object
    param: str
    nu: float
    gamma: float
    factory: object = None
    periods: int = 1
    _cache: dict = field(default_factory=dict, repr=False)

    n: int = 0
    scale: float = 1.0
    h: float = 1e-6
    two_point: bool = False
    difference: str = "central"  # of the shooting Jacobian (ujoint.continuation.MapProblem)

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

    def period_map(self, X, p):  # pragma: no cover - abstract
        raise NotImplementedError

    def amplitudes(self, p, x) -> dict:  # pragma: no cover - abstract
        raise NotImplementedError

    def exact(self, p):
        """(state, J) of the steady state where the model gives it without iteration (a
        linear model's affine map), else None."""
        return None

    def problem(self, p_scale_: float = 1.0) -> cont.MapProblem:
        def valid_map(X, p):
            _, nu, gamma = self.at(p)
            if nu <= 0 or gamma < 0:
                raise SolverError(f"the branch left the valid range (nu = {nu:g}, "
                                  f"Gamma = {gamma:g})")
            return self.period_map(X, p)

        return cont.MapProblem(valid_map, self.n, scale=self.scale, p_scale=p_scale_, h=self.h,
                               two_point=self.two_point, difference=self.difference)


@dataclass
class SteadyStateResult(Result):
    """A periodic steady state: ``state`` at the start of its period (the model's own
    coordinates: a reduced model's state at tau = 0; a multibody model's start
    coefficients), its ``amplitudes`` (:data:`MEASURES`), its Floquet multipliers (per
    period pi, or per ``periods`` periods) and the shooting's residual and Newton steps."""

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


def solve(fam: Family, p: float, x0=None, tol: float = 1e-10, max_newton: int = 20,
          max_step: float | None = None) -> SteadyStateResult:
    """The steady state of ``fam`` at parameter ``p`` (exact where the family gives it, by
    shooting from ``x0``, default the undeflected shaft, otherwise; ``max_step``:
    :func:`ujoint.continuation.fixed_point`'s)."""
    return _solve(fam, p, x0, tol, max_newton, max_step)[0]


def _solve(fam, p, x0=None, tol=1e-10, max_newton=20, max_step=None):
    """:func:`solve`'s result and the period map's Jacobian there."""
    model, nu, gamma = fam.at(p)
    check_point(nu, gamma)
    ex = fam.exact(p)
    prob = fam.problem()
    if ex is not None:
        x, J = ex
        steps = 0
    else:
        x0 = np.zeros(fam.n) if x0 is None else np.asarray(x0, dtype=float)
        x, J, steps = cont.fixed_point(prob, x0, p, tol=tol, max_newton=max_newton,
                                       max_step=max_step)
    residual = float(np.linalg.norm(cont.residual(prob, x, p)) / fam.scale)
    return SteadyStateResult(case=model.case.name, model=model.name, nu=float(nu),
                             gamma=float(gamma), state=np.asarray(x), multipliers=cont.multipliers(J),
                             amplitudes=fam.amplitudes(p, x), periods=fam.periods,
                             residual=residual, newton_steps=int(steps)), J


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
                "bifurcations": [{k: v for k, v in b.items() if k not in ("multipliers", "state")}
                                 for b in self.bifurcations],
                "stop": self.stop, "periods": self.periods}

    def peak(self) -> dict:
        """The largest displacement on the branch and where. At an interior maximum: the
        vertex of the parabola through it and its two neighbours, in the parameter where it
        is monotone through them and their spacings in it are within
        :data:`PEAK_SPACING_RATIO`, else (the peak at or next to a fold, where the amplitude
        is not a smooth function of the parameter) in the arclength, with the parameter there
        on the parabola through the same points; good to the step's cube."""
        a = np.asarray(self.amplitude["displacement"], dtype=float)
        p = np.asarray(self.values, dtype=float)
        i = int(np.argmax(a))
        where, top = float(p[i]), float(a[i])
        dp = ((abs(p[i] - p[i - 1]), abs(p[i + 1] - p[i])) if 0 < i < len(a) - 1
              else (0.0, 0.0))
        if 0 < i < len(a) - 1 and (p[i - 1] - p[i]) * (p[i + 1] - p[i]) < 0 \
                and max(dp) <= PEAK_SPACING_RATIO * min(dp):
            # the parameter is monotone through the peak, and evenly enough spaced there that
            # the peak is not at a fold: the parabola a(p). (Next to a fold the amplitude goes
            # as a square root of the parameter: a neighbour just past the fold at nearly the
            # same parameter made that parabola's vertex overshoot by 8 % on a drawn case.)
            c = np.polyfit(p[i - 1:i + 2], a[i - 1:i + 2], 2)
            v = -c[1] / (2 * c[0]) if c[0] < 0 else math.nan
            if min(p[i - 1], p[i + 1]) <= v <= max(p[i - 1], p[i + 1]):
                where, top = float(v), float(np.polyval(c, v))
        elif 0 < i < len(a) - 1:
            # at or next to a fold: a chord arclength in the branch's own ranges (each of p and a scaled to 1)
            span_p = max(float(np.ptp(p)), 1e-300)
            span_a = max(float(np.ptp(a)), 1e-300)
            s = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(p) / span_p,
                                                          np.diff(a) / span_a))])
            w = slice(i - 1, i + 2)
            c = np.polyfit(s[w], a[w], 2)
            if c[0] < 0:
                v = -c[1] / (2 * c[0])
                if s[i - 1] <= v <= s[i + 1]:
                    top = float(np.polyval(c, v))
                    where = float(np.polyval(np.polyfit(s[w], p[w], 2), v))
        return {"param": where, "displacement": top, "stable": bool(self.stable[i]),
                "interior": bool(0 < i < len(a) - 1)}

    def folds(self) -> list[float]:
        """The parameter values of the branch's folds, in order along the branch."""
        return [float(b["param"]) for b in self.bifurcations if b["kind"] == "fold"]

    def plot(self, ax=None):
        from .plotting import plot_branch

        return plot_branch(self, ax=ax)


def trace(fam: Family, start: float, end: float, ds: float = 0.02, ds_max: float = 2.0,
          max_points: int = 400, max_dp: float = 0.02, x0=None, tol: float = 1e-9,
          doubled_from: cont.Point | None = None, max_angle: float = 0.15) -> BranchResult:
    """The branch of ``fam``'s steady states from ``start`` to ``end`` of its parameter
    (:func:`ujoint.continuation.continue_branch`; ``doubled_from``: a period-doubling point,
    the period-2 branch from it), with each point's amplitudes. An orbit whose amplitude
    the model cannot measure (it leaves the model's domain) ends the branch there.
    ``max_angle``: the largest turn of the tangent per step (rad; larger: fewer points,
    the bifurcations still located to the same tolerance)."""
    prob = fam.problem(p_scale(fam.param, start, end))
    if doubled_from is not None:
        data = cont.switch_branch(prob, doubled_from, end, ds=ds, ds_max=ds_max,
                                  max_points=max_points, max_dp=max_dp, tol=tol,
                                  max_angle=max_angle)
        fam.periods = 2
    else:
        if x0 is None:
            x0 = solve(fam, start, tol=tol).state
        data = cont.continue_branch(prob, x0, start, end, ds=ds, ds_max=ds_max,
                                    max_points=max_points, max_dp=max_dp, tol=tol,
                                  max_angle=max_angle)
    amps = {k: [] for k in MEASURES}
    for i, pt in enumerate(data.points):
        try:
            a = fam.amplitudes(pt.p, pt.x)
        except SolverError as exc:
            if i == 0:
                raise
            data.points = data.points[:i]
            data.bifurcations = [b for b in data.bifurcations if b.index < i - 1]
            data.stop = f"the orbit at {fam.param} = {pt.p:.6g} leaves the model's domain ({exc})"
            break
        for k in MEASURES:
            amps[k].append(a[k])
    bifs = [{"kind": b.kind, "param": float(b.point.p), "index": int(b.index),
             "displacement": fam.amplitudes(b.point.p, b.point.x)["displacement"],
             "multipliers": b.point.multipliers, "state": b.point.x} for b in data.bifurcations]
    model = fam.model
    return BranchResult(case=model.case.name, model=model.name, param=fam.param,
                        nu=float(fam.nu), gamma=float(fam.gamma),
                        values=np.array([p.p for p in data.points]),
                        states=np.array([p.x for p in data.points]),
                        amplitude={k: np.array(v) for k, v in amps.items()},
                        multipliers=np.array([p.multipliers for p in data.points]),
                        bifurcations=bifs, stop=data.stop, periods=fam.periods)


@dataclass
class AttractorResult(Result):
    """What a time response settles to, found and characterised: ``kind`` "periodic" (a
    stable fixed point of the map over ``periods`` periods, its ``state``, ``amplitudes``
    and ``multipliers``) or "not periodic" (no stable orbit of at most :data:`MAX_PERIODS`
    periods near the response: quasi-periodic or chaotic). ``section_spread``: how far the
    response's last section points :data:`MAX_PERIODS` periods apart scatter (state
    scales; near zero on any orbit looked for). ``distance``: the response's last section
    point from the orbit (state scales); ``tried``: every period tried and what it gave."""

    case: str
    model: str
    nu: float
    gamma: float
    kind: str
    periods: int | None
    state: np.ndarray | None
    multipliers: np.ndarray | None
    amplitudes: dict | None
    distance: float | None
    section_spread: float
    tried: list

    @property
    def stable(self) -> bool:
        return self.multipliers is not None and bool(np.max(np.abs(self.multipliers)) < 1.0)

    def _view(self):
        return {"case": self.case, "model": self.model, "nu": self.nu, "gamma": self.gamma,
                "kind": self.kind, "periods": self.periods, "amplitudes": self.amplitudes,
                "spectral_radius": (None if self.multipliers is None
                                    else float(np.max(np.abs(self.multipliers)))),
                "distance": self.distance, "section_spread": self.section_spread,
                "tried": self.tried}


MAX_PERIODS = 4  # orbits of 1, 2 and 4 periods are looked for (a period-doubling cascade's first steps)


def find_attractor(family_of, section, start_of=None, tol: float = 1e-9,
                   max_step: float | None = None) -> AttractorResult:
    """The attractor a time response approaches. ``family_of(k)``: the model's
    :class:`Family` over k periods at the response's (nu, Gamma); ``section``: the
    response's states at the start of every period, in time order (the last ones near the
    attractor); ``start_of(fam, z)``: the family's own start for a section state (default:
    the state itself). For k = 1, 2, 4 the fixed point of the k-period map is shot for from
    the last section point; the first one found that is stable and that the response
    approaches (its deviation from the orbit, in the k-period map's eigenvectors, summed, is
    smaller at the last section point than at the first one compared) is the attractor."""
    section = np.asarray(section, dtype=float)
    if section.ndim != 2 or len(section) < 4 * MAX_PERIODS:
        raise InputError(f"find_attractor: need at least {4 * MAX_PERIODS} section states, "
                         f"got {len(section)}")
    tried = []
    fam1 = family_of(1)
    scale = fam1.scale
    # points MAX_PERIODS periods apart coincide on any orbit looked for; how far they scatter
    tail = section[::-1][::MAX_PERIODS][:8]
    spread = float(np.max(np.linalg.norm(tail - tail.mean(axis=0), axis=1)) / scale)
    k = 1
    while k <= MAX_PERIODS:
        fam = family_of(k)
        p = fam.nu
        x0 = section[-1] if start_of is None else start_of(fam, section[-1])
        try:
            res, J = _solve(fam, p, x0=x0, tol=tol, max_step=max_step)
        except SolverError as exc:
            tried.append({"periods": k, "result": f"no fixed point ({exc})"})
            k *= 2
            continue
        # the orbit's state at the section, in the section's own coordinates
        z = res.state if start_of is None else \
            fam.period_map(np.atleast_2d(res.state), p)[0][:fam.n]
        # the response's deviation from it in the map's eigenvectors, every k periods: near a
        # stable orbit each component shrinks by its multiplier at every step, so their sum
        # falls (the plain distance need not: two complex pairs spiral in and beat)
        dev = section[len(section) - 1::-k][::-1] - z
        try:
            c = np.abs(np.linalg.solve(np.linalg.eig(J)[1], dev.T)).sum(axis=0) / scale
        except np.linalg.LinAlgError:
            c = np.linalg.norm(dev, axis=1) / scale
        d_last = float(np.linalg.norm(dev[-1]) / scale)
        m_first, m_last = float(c[0]), float(c[-1])
        radius = float(np.max(np.abs(res.multipliers)))
        note = {"periods": k, "spectral_radius": radius, "distance": d_last,
                "modal_deviation_first": m_first, "modal_deviation_last": m_last,
                "displacement": res.amplitudes["displacement"]}
        if res.stable and m_last < m_first:
            tried.append({**note, "result": "the attractor"})
            return AttractorResult(case=res.case, model=res.model, nu=res.nu, gamma=res.gamma,
                                   kind="periodic", periods=k, state=res.state,
                                   multipliers=res.multipliers, amplitudes=res.amplitudes,
                                   distance=d_last, section_spread=spread, tried=tried)
        tried.append({**note, "result": "unstable" if not res.stable else
                      "not approached by the response"})
        k *= 2
    model = fam1.model
    return AttractorResult(case=model.case.name, model=model.name, nu=float(fam1.nu),
                           gamma=float(fam1.gamma), kind="not periodic", periods=None,
                           state=None, multipliers=None, amplitudes=None, distance=None,
                           section_spread=spread, tried=tried)


# the peak's parabola in the parameter needs its two spacings within this ratio: a much
# closer neighbour is the sign of a fold next to the peak (see BranchResult.peak)
PEAK_SPACING_RATIO = 3.0
