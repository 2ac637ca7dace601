"""Periodic steady states by shooting, and their branches by pseudo-arclength continuation.

The machines here are forced or parametrically excited with a known period T (pi in
tau = Omega t for the joint's 2 Omega excitation), so a periodic steady state is a fixed
point of the period map ``P(x; p)`` and needs no phase condition. This module knows no
model: a :class:`MapProblem` gives ``P`` on a batch of states at a parameter value, and
everything (the shooting Jacobian, the multipliers, the branch, its bifurcations) follows:

1. **Shooting.** ``G(x, p) = P(x; p) - x``; its Jacobian ``J - I`` with ``J = dP/dx`` by
   central differences (all ``2 n + 1`` states in one batch). The eigenvalues of ``J`` at a
   fixed point are its Floquet multipliers (stable when all lie inside the unit circle).
2. **Continuation.** Pseudo-arclength in ``y = (x, p)`` (Keller): predictor along the unit
   tangent, corrector by Newton on ``[G(y) = 0, t . (y - y_pred) = 0]``; the step grows by
   1.4 after a corrector of at most 3 iterations and halves after a failed one, between
   ``ds_min`` and ``ds_max``; the tangent keeps its orientation (``t_new . t_old > 0``).
   The arclength is measured in scaled variables (``scale`` of x, ``p_scale`` of p) so
   that a branch of millimetre amplitudes over a speed ratio of 0.06 has steps of both.
3. **Bifurcations** between neighbouring points, each located by bisection of the step
   from the earlier point until the test function's bracket is below ``locate_tol`` of
   the arclength:

   * fold (limit point): the tangent's ``p`` component changes sign (the amplitude curve
     turns back; one multiplier passes through +1);
   * period doubling: ``det(I + J)`` changes sign (a real multiplier passes through -1);
   * Neimark-Sacker: a complex pair crosses the unit circle (``prod (|s|^2 - 1)`` over the
     complex pairs changes sign, their number unchanged).

4. **Branch switching** at a period doubling: the doubled branch (fixed points of
   ``P o P``) leaves the point along the critical eigenvector, at right angles to the
   period-1 branch in ``x``; :func:`switch_branch` starts its continuation there with that
   tangent.

A corrector that does not converge at ``ds_min`` ends the branch with the reason; a point
is never returned unconverged.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from .errors import InputError, SolverError

KINDS = ("fold", "period-doubling", "neimark-sacker")
FAST = 4  # corrector iterations after which the step may grow


@dataclass
class MapProblem:
    """``period_map(X, p)``: the period map at parameter ``p`` on each row of ``X``
    (shape (m, n)); ``n`` states; ``h`` the difference step of the Jacobian in units of
    ``scale`` (the size of a state), ``hp`` that of dP/dp relative to ``p_scale``.

    ``two_point``: the rows of ``X`` are not the states themselves but coordinates of a
    start from which the state is *measured* twice, at the start of a period and one period
    later (a multibody run whose start the solver adjusts to its constraints); the map
    returns both, ``[z0, z1]`` (shape (m, 2 n)). Then ``G = z1 - z0``, its Jacobian
    ``Y - X`` (``X = dz0/dx``, ``Y = dz1/dx``), and the period map's Jacobian, whose
    eigenvalues are the multipliers, ``Y X^-1``.

    ``difference``: the Jacobian's differences, ``"central"`` (2 n + 1 maps, error O(h^2))
    or ``"forward"`` (n + 1 maps, O(h)): for a map whose every evaluation is a simulation
    with its own solver error far above h^2 (a multibody run), forward differences lose
    nothing measurable and cost half."""

    period_map: Callable[[np.ndarray, float], np.ndarray]
    n: int
    scale: float = 1.0
    p_scale: float = 1.0
    h: float = 1e-6
    hp: float = 1e-6
    two_point: bool = False
    difference: str = "central"

    def __post_init__(self):
        if self.difference not in ("central", "forward"):
            raise InputError(f"difference must be 'central' or 'forward', got {self.difference!r}")

    def __call__(self, X, p):
        return np.asarray(self.period_map(np.atleast_2d(X), float(p)), dtype=float)

    def doubled(self) -> "MapProblem":
        """The map over two periods (the period-2 orbits are its fixed points)."""
        if self.two_point:
            raise InputError("a two-point map cannot be composed with itself: measure it over "
                             "two periods instead")
        return MapProblem(lambda X, p: self.period_map(self.period_map(X, p), p), self.n,
                          self.scale, self.p_scale, self.h, self.hp,
                          difference=self.difference)


def _split(problem, Z):
    """(states at the start of the period, states one period later) of a batch."""
    if problem.two_point:
        return Z[:, :problem.n], Z[:, problem.n:]
    return None, Z


def map_and_jacobian(problem: MapProblem, x, p):
    """(P(x), dP/dx) by the problem's differences, one batch of maps."""
    if problem.two_point:
        raise InputError("map_and_jacobian: a two-point map has no P(x); use shooting()")
    g, A, J = shooting(problem, x, p)
    return g + x, J


def shooting(problem: MapProblem, x, p):
    """(G, dG/dx, J) at (x, p) by the problem's differences, one batch of 2 n + 1 maps
    (central) or n + 1 (forward): the residual ``G`` (``P(x) - x``, or ``z1 - z0`` for a
    two-point map), its Jacobian and the period map's Jacobian ``J`` (multipliers)."""
    n, h = problem.n, problem.h * problem.scale
    E = h * np.eye(n)
    if problem.difference == "forward":
        Z0, Z1 = _split(problem, problem(np.vstack([x[None], x + E]), p))

        def diff(Z):
            return (Z[1:] - Z[0]).T / h
    else:
        Z0, Z1 = _split(problem, problem(np.vstack([x[None], x + E, x - E]), p))

        def diff(Z):
            return (Z[1:n + 1] - Z[n + 1:]).T / (2 * h)
    Y = diff(Z1)
    if Z0 is None:
        return Z1[0] - x, Y - np.eye(n), Y
    X = diff(Z0)
    if np.linalg.cond(X) > 1e8:
        raise SolverError(f"at p = {p:g} the measured start states are degenerate (condition "
                          f"{np.linalg.cond(X):.1e})")
    return Z1[0] - Z0[0], Y - X, Y @ np.linalg.inv(X)


def residual(problem: MapProblem, x, p) -> np.ndarray:
    """G(x, p): ``P(x) - x``, or ``z1 - z0`` for a two-point map (one map)."""
    z0, z1 = _split(problem, problem(np.atleast_2d(x), p))
    return z1[0] - (np.asarray(x, dtype=float) if z0 is None else z0[0])


def _dp(problem, x, p):
    """dG/dp by central differences."""
    hp = problem.hp * problem.p_scale
    return (residual(problem, x, p + hp) - residual(problem, x, p - hp)) / (2 * hp)


def multipliers(J) -> np.ndarray:
    w = np.linalg.eigvals(J)
    return w[np.argsort(-np.abs(w))]


def fixed_point(problem: MapProblem, x0, p, tol: float = 1e-10, max_newton: int = 20,
                max_step: float | None = None):
    """(x, J, Newton steps): the fixed point of ``P(.; p)`` from ``x0`` (shooting). The
    residual ``|G(x)|`` is judged against ``tol`` times ``scale``. ``max_step`` (in units
    of ``scale``): a longer Newton step is shortened to it (far from a large steady state
    the first step from the linearization overshoots); shortened steps have their own
    budget of ``max_newton`` besides the full ones."""
    x = np.array(x0, dtype=float)
    k = short = 0
    while True:
        r, A, J = shooting(problem, x, p)
        if np.linalg.norm(r) <= tol * problem.scale:
            return x, J, k
        if k == max_newton or short == max_newton:
            raise SolverError(f"shooting at p = {p:g}: no fixed point in {k} Newton steps and "
                              f"{short} shortened ones (residual "
                              f"{np.linalg.norm(r) / problem.scale:.1e})")
        dx = -np.linalg.solve(A, r)
        size = float(np.linalg.norm(dx)) / problem.scale
        if max_step is not None and size > max_step:
            dx *= max_step / size
            short += 1
        else:
            k += 1
        x = x + dx


@dataclass
class Point:
    """One converged point of a branch: state x at the start of the period, parameter p,
    the multipliers, the unit tangent (scaled) and the test functions."""

    p: float
    x: np.ndarray
    multipliers: np.ndarray
    tangent: np.ndarray
    s: float = 0.0  # arclength from the branch's start (scaled)
    J: np.ndarray | None = field(default=None, repr=False)  # dP/dx there
    dp: np.ndarray | None = field(default=None, repr=False)  # dG/dp there
    A: np.ndarray | None = field(default=None, repr=False)  # dG/dx there

    @property
    def stable(self) -> bool:
        return bool(np.max(np.abs(self.multipliers)) < 1.0)

    def tests(self) -> dict:
        w = self.multipliers
        cpx = w[np.abs(w.imag) > 1e-9 * np.maximum(np.abs(w), 1e-300)]
        upper = cpx[cpx.imag > 0]
        return {"fold": float(self.tangent[-1]),
                "period-doubling": float(np.prod(1.0 + w).real),
                "neimark-sacker": (float(np.prod(np.abs(upper) ** 2 - 1.0)), len(upper))}


@dataclass
class Bifurcation:
    kind: str
    index: int  # the branch point just before it
    point: Point


@dataclass
class BranchData:
    points: list = field(default_factory=list)
    bifurcations: list = field(default_factory=list)
    stop: str = ""  # why the branch ended


class _Stepper:
    """Predictor-corrector steps in scaled variables y = (x / scale, p / p_scale)."""

    def __init__(self, problem, tol, max_newton):
        self.pr, self.tol, self.max_newton = problem, tol, max_newton
        self.sx, self.sp = problem.scale, problem.p_scale

    def y(self, x, p):
        return np.append(x / self.sx, p / self.sp)

    def xp(self, y):
        return y[:-1] * self.sx, float(y[-1] * self.sp)

    def tangent(self, x, p, A, previous=None, dp=None):
        """Unit tangent of G = 0 at (x, p) in scaled variables (``A = dG/dx``), oriented
        along ``previous``."""
        dp = _dp(self.pr, x, p) if dp is None else dp
        A = np.hstack([A * self.sx, (dp * self.sp)[:, None]])
        # the null vector of the n x (n+1) Jacobian: the last right singular vector
        t = np.linalg.svd(A)[2][-1]
        if previous is not None and t @ previous < 0:
            t = -t
        return t / np.linalg.norm(t)

    def correct(self, y_pred, t, base: "Point"):
        """Newton on [G = 0, t . (y - y_pred) = 0], first as a chord iteration with the
        Jacobian of the branch's last point ``base`` (one map per iteration instead of
        2 n + 1: a step is short against the branch's curvature), then with dG/dx at every
        iterate and dG/dp of ``base`` (it changes slowly along the branch), and if that
        fails, dG/dp at every iterate too (near a symmetric branch, where it vanishes on
        it); (y, (dG/dx, J) at y, iterations) or None."""
        return (self._newton(self._chord, y_pred, t, base)
                or self._newton(self._iterate, y_pred, t, base.dp)
                or self._newton(self._iterate, y_pred, t, None))

    def _newton(self, method, y_pred, t, base):
        try:
            return method(y_pred, t, base)
        except SolverError:  # the map failed there (e.g. left the model's domain): a failed step
            return None

    def _chord(self, y_pred, t, base):
        if base.A is None or base.dp is None:
            return None
        M = np.vstack([np.hstack([base.A, (base.dp * self.sp / self.sx)[:, None]]), t[None]])
        y, before = y_pred.copy(), math.inf
        for k in range(2 * self.max_newton):
            x, p = self.xp(y)
            g = residual(self.pr, x, p) / self.sx
            c = t @ (y - y_pred)
            size = math.hypot(float(np.linalg.norm(g)), abs(c))
            if not math.isfinite(size) or size > 0.5 * before:  # not contracting: give up
                return None
            if np.linalg.norm(g) <= self.tol and abs(c) <= self.tol and k > 0:
                _, A, J = shooting(self.pr, x, p)
                return y, (A, J), (k + 1) // 2
            before = size
            try:
                y = y - np.linalg.solve(M, np.append(g, c))
            except np.linalg.LinAlgError:
                return None
        return None

    def _iterate(self, y_pred, t, dp_base):
        y = y_pred.copy()
        for k in range(self.max_newton):
            x, p = self.xp(y)
            g, A, J = shooting(self.pr, x, p)
            dp = (_dp(self.pr, x, p) if dp_base is None else dp_base) * self.sp / self.sx
            g = g / self.sx
            c = t @ (y - y_pred)
            if not np.all(np.isfinite(g)):
                return None
            if np.linalg.norm(g) <= self.tol and abs(c) <= self.tol and k > 0:
                return y, (A, J), k
            A = np.vstack([np.hstack([A, dp[:, None]]), t[None]])
            try:
                dy = np.linalg.solve(A, -np.append(g, c))
            except np.linalg.LinAlgError:
                return None
            if not np.all(np.isfinite(dy)):
                return None
            y = y + dy
        return None

    def point(self, y, AJ, t_prev, s):
        x, p = self.xp(y)
        A, J = AJ
        dp = _dp(self.pr, x, p)
        return Point(p, x, multipliers(J), self.tangent(x, p, A, t_prev, dp), s, J, dp, A)


# a complex pair within this of the unit circle (in |s|^2 - 1, their product) is on it: a
# conservative system's pairs stay there to the integration's error; no crossing is read
# from the sign of that noise
ON_THE_CIRCLE = 1e-6


def _sign(kind, pt: Point) -> tuple:
    """(sign of the test function, or 0 where it is undecided; the number of complex
    pairs for the Neimark-Sacker test)."""
    v = pt.tests()[kind]
    if kind == "neimark-sacker":
        v, pairs = v
        if pairs == 0 or abs(v) <= ON_THE_CIRCLE:
            return 0, pairs
        return (1 if v > 0 else -1), pairs
    return (0 if v == 0 else 1 if v > 0 else -1), None


def continue_branch(problem: MapProblem, x0, p0: float, p_end: float, ds: float = 0.02,
                    ds_min: float = 1e-5, ds_max: float = 2.0, max_points: int = 400,
                    tol: float = 1e-9, max_newton: int = 8, locate_tol: float = 1e-4,
                    max_angle: float = 0.15, max_dp: float = 0.02,
                    tangent=None) -> BranchData:
    """The branch of fixed points of ``problem`` from (x0, p0) (corrected first) until p
    passes ``p_end`` (or ``max_points``), with its bifurcations located (module docstring).
    A step is also halved when the tangent turns by more than ``max_angle`` (rad) and is
    kept below ``max_dp`` (scaled) in p, so that a curve is resolved where it bends and a
    flat one still has points. ``tangent``: the initial scaled tangent (default: the one
    towards ``p_end``)."""
    if not (math.isfinite(p0) and math.isfinite(p_end)) or p0 == p_end:
        raise InputError(f"continuation: need finite p0 != p_end, got {p0!r}, {p_end!r}")
    for name, v in (("ds", ds), ("ds_min", ds_min), ("ds_max", ds_max), ("max_angle", max_angle)):
        if not (math.isfinite(v) and v > 0):
            raise InputError(f"continuation: {name} must be > 0, got {v!r}")
    st = _Stepper(problem, tol, max_newton)
    direction = math.copysign(1.0, p_end - p0)
    if tangent is None:
        x, _, _ = fixed_point(problem, x0, p0, tol=tol)
        _, A, J = shooting(problem, x, p0)
        t = st.tangent(x, p0, A)
        if t[-1] * direction < 0:
            t = -t
    else:
        x = np.asarray(x0, dtype=float)
        _, A, J = shooting(problem, x, p0)
        t = np.asarray(tangent, dtype=float) / np.linalg.norm(tangent)
    out = BranchData([Point(p0, x, multipliers(J), t, 0.0, J, _dp(problem, x, p0), A)])
    decided = {k: _sign(k, out.points[0]) for k in KINDS}
    decided = {k: v for k, v in decided.items() if v[0] != 0}
    while len(out.points) < max_points:
        last = out.points[-1]
        y0 = st.y(last.x, last.p)
        ds = min(ds, max_dp / max(abs(last.tangent[-1]), 1e-12))
        new = None
        while ds >= ds_min:
            res = st.correct(y0 + ds * last.tangent, last.tangent, last)
            if res is not None:
                y, J, iters = res
                try:
                    new = st.point(y, J, last.tangent, last.s + ds)
                except SolverError:
                    new = None
                    ds *= 0.5
                    continue
                # and whose state keeps its direction: a state that reverses in one step
                # has jumped through zero amplitude onto another part of the curve (a long
                # step down a resonance's upper branch lands on the lower branch, which then
                # passes its two folds again); a branch's state turns gradually
                if (new.tangent @ last.tangent >= math.cos(max_angle)
                        and float(np.dot(new.x / st.sx, last.x / st.sx)) >= 0.0):
                    break
                new = None
            ds *= 0.5
        if new is None:
            out.stop = f"the corrector did not converge at the smallest step {ds_min:g} " \
                       f"(p = {last.p:.6g})"
            return out
        for kind in KINDS:
            # against the last point whose sign was decided (a point may land on the crossing)
            sg, pairs = _sign(kind, new)
            before = decided.get(kind)
            if before is not None and before[1] != pairs:  # pairs formed or split: restart
                decided.pop(kind)
                before = None
            if sg == 0:
                continue
            if before is not None and before[0] == -sg:
                at = _sign(kind, last)[0] == -sg
                out.bifurcations.append(Bifurcation(
                    kind, len(out.points) - 1,
                    _locate(st, kind, last, new, -sg, locate_tol) if at else last))
            decided[kind] = (sg, pairs)
        out.points.append(new)
        if (new.p - p_end) * direction >= 0:
            out.stop = "reached the end of the parameter range"
            return out
        if iters <= FAST:
            ds = min(ds * 1.5, ds_max)
    out.stop = f"stopped after {max_points} points"
    return out


def _locate(st: _Stepper, kind: str, a: Point, b: Point, sign_a: int, tol: float) -> Point:
    """The point between a (test sign ``sign_a``) and b where ``kind``'s test function
    changes sign (bisection of the step from a)."""
    lo, hi, best = 0.0, b.s - a.s, b
    y0 = st.y(a.x, a.p)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        res = st.correct(y0 + mid * a.tangent, a.tangent, a)
        if res is None:
            break
        y, J, _ = res
        m = st.point(y, J, a.tangent, a.s + mid)
        if _sign(kind, m)[0] == sign_a:
            lo = mid
        else:
            hi, best = mid, m
    return best


def switch_branch(problem: MapProblem, at: Point, p_end: float, ds: float = 0.02,
                  **options) -> BranchData:
    """The period-doubled branch from a period-doubling point ``at`` of ``problem``'s branch:
    fixed points of P o P leaving ``at`` along the eigenvector of the multiplier nearest -1,
    continued towards ``p_end`` (options: those of :func:`continue_branch`)."""
    from .options import check, keywords

    check("switch_branch", options, keywords(continue_branch) - {"tangent", "ds"})
    if problem.two_point:
        raise InputError("switch_branch: branch switching needs a one-point period map (P o P "
                         "is its doubled map); a two-point map cannot be composed")
    _, J = map_and_jacobian(problem, at.x, at.p)
    w, V = np.linalg.eig(J)
    k = int(np.argmin(np.abs(w + 1.0)))
    if abs(w[k] + 1.0) > 0.05:
        raise InputError(f"switch_branch: no multiplier near -1 at p = {at.p:g} (nearest "
                         f"{w[k]:.4g})")
    v = np.real(V[:, k])
    t = np.append(v / problem.scale, 0.0)
    doubled = problem.doubled()
    return continue_branch(doubled, at.x, at.p, p_end, ds=ds, tangent=t, **options)
