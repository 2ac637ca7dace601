"""Floquet multipliers of a non-linear reduced model about its periodic steady motion.

Eq 21 is the linearization of eqs 19-20 about the undeflected shaft. With an angled joint
(alpha0, delta0 != 0) the undeflected shaft is not a solution of eqs 19-20: the torque's
moment through the bent joint deflects the shaft (a mean offset plus a 2 Omega part), and
the shaft's stability is that of the periodic motion it actually runs in. This module
finds that motion and its multipliers for the non-linear rigid model of eqs 19-20
(``rhs(nu, gamma)(tau, x)``, forcing of period pi in tau) and for the exact Hooke joint of
:mod:`.hooke_exact`, each through its compiled, batched fixed-step map
(``fixed_step_map``; eqs 19-20 with the exact speed ratio, else DOP853 over ``rhs``):

1. **Shooting.** The period map ``P(x)`` is one integration over ``[0, pi]``; its Jacobian
   ``J`` by central differences (step ``h``), all ``2 n + 1`` integrations in one batch.
   Newton on ``P(x) = x``, ``x <- x + (I - J)^-1 (P(x) - x)``, until the period residual is
   below ``tol`` (relative to the orbit's size, or to 1e-3 for an orbit smaller than that),
   continued in the torque from the unloaded shaft (``continuation`` stages) so that it
   follows the small steady motion and does not jump to a large resonant one.
2. **Multipliers.** The eigenvalues of ``J`` at the fixed point: growth per revolution
   ``2 ln|sigma|``, each named by the at-rest mode of the linear rigid model of the same case
   that dominates its eigenvector (:func:`.frequencies.dominant_modes`; the exact joint's
   eigenvectors are first carried to the bearing-end angles). Error estimate: the spectral
   radius from the Jacobian at ``h`` against ``2 h`` (central differences are second order in
   h), and for a compiled map's fixed steps the radius at 4/5 of the steps (order 8).

It is the reduced models' independent counterpart of :func:`multibody.floquet.period_map`
about the multibody model's steady motion.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ujoint.cases import check_nu
from ujoint.continuation import MapProblem, map_and_jacobian
from ujoint.errors import InputError, SolverError
from ujoint.results import MultiplierResult

from .frequencies import dominant_modes, modes_at_rest


def compiled_map(model, nu, gamma, steps=None):
    """The model's compiled fixed-step period map (the exact joint's half-turn map, eqs
    19-20's with the exact speed ratio), or None."""
    get = getattr(model, "fixed_step_map", None)
    return None if get is None else get(nu, gamma, steps)


def batched_period_map(model, nu, gamma, rtol, where, steps=None):
    """``P(X)`` on rows of X: the model's compiled fixed-step map (:func:`compiled_map`),
    or one DOP853 integration over pi per row of ``model.rhs``."""
    P = compiled_map(model, nu, gamma, steps)
    if P is not None:
        return P
    f = model.rhs(nu, gamma)

    def one_by_one(X):
        out = []
        for x in X:
            sol = solve_ivp(f, (0.0, math.pi), x, method="DOP853", rtol=rtol, atol=1e-14)
            if not sol.success:
                raise SolverError(f"{where}: one-period integration failed: {sol.message}")
            out.append(sol.y[:, -1])
        return np.array(out)

    def P(X):
        # every row in one integration where the right-hand side is elementwise in the state
        # (takes the columns of a (2n, m) array; checked on the rows themselves): the rows
        # share the steps, which also makes the central differences of the Jacobian smooth
        X = np.atleast_2d(X)
        shape = X.T.shape
        if len(X) > 1 and not _columnwise(f, X):
            return one_by_one(X)

        def g(tau, y):
            return np.asarray(f(tau, y.reshape(shape))).ravel()

        sol = solve_ivp(g, (0.0, math.pi), X.T.ravel(), method="DOP853", rtol=rtol, atol=1e-14)
        if not sol.success:
            raise SolverError(f"{where}: one-period integration failed: {sol.message}")
        return sol.y[:, -1].reshape(shape).T

    return P


def _columnwise(f, X) -> bool:
    """Whether ``f(tau, Y)`` on a (2n, m) array gives each column's right-hand side."""
    try:
        Y = np.asarray(f(0.1, X.T))
    except Exception:  # noqa: BLE001  (a right-hand side written for one state)
        return False
    cols = np.array([np.asarray(f(0.1, x)) for x in X[:2]]).T
    return Y.shape == X.T.shape and np.allclose(Y[:, :2], cols, rtol=1e-12, atol=1e-300)


def _map_and_jacobian(P, x, h):
    """(P(x), dP/dx) by central differences with the absolute step h, one batch of 2 n + 1
    rows (:func:`ujoint.continuation.map_and_jacobian`)."""
    return map_and_jacobian(MapProblem(lambda X, p: P(X), len(x), h=h), x, 0.0)


def _to_bearing_angles(model, x, X):
    """Eigenvectors ``X`` of the exact joint's map (joint coordinates at orbit state x)
    carried to the bearing-end angles (gamma, beta, gamma', beta') of the linear models."""
    e = 1e-7
    L = np.empty((4, 4))
    for j in range(4):
        d = np.zeros(4)
        d[j] = e
        L[:, j] = (model.lateral(x + d, 0.0) - model.lateral(x - d, 0.0)) / (2 * e)
    # (k_x, k_y) = (sin b cos g, -sin g) ~ (beta, -gamma) at small angles
    T = np.array([[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 0, -1], [0, 0, 1, 0]], dtype=float)
    return T @ L @ X


def orbit_multipliers(model, nu: float, gamma: float, linear=None, h: float = 1e-6,
                      rtol: float = 1e-11, tol: float = 1e-9, max_newton: int = 12,
                      continuation: int = 4) -> MultiplierResult:
    """Multipliers of ``model`` about its periodic steady motion at (nu, Gamma) (see the
    module docstring). ``settings`` of the result holds the orbit (``orbit_state``: the
    state at tau = 0, ``orbit_deg``: its largest bearing-end angle), the period residual and
    the Newton steps."""
    check_nu(nu)
    if not (math.isfinite(gamma) and gamma >= 0):
        raise InputError(f"gamma must be finite and >= 0, got {gamma!r}")
    exact = hasattr(model, "lateral")  # joint coordinates (the exact joint)
    fixed = compiled_map(model, nu, gamma) is not None
    if linear is None:  # names the multipliers by the at-rest modes, which every law shares
        from .rigid import RigidLinear

        linear = RigidLinear(model.case.with_idealization(load_law="driving-torque"))
    where = f"{model.case.name}, {model.name}, nu = {nu:g}, Gamma = {gamma:g}"
    steps = 0
    x = np.zeros(2 * model.n_dof)
    residual = 0.0
    for share in np.linspace(0.0, 1.0, continuation + 1)[1:]:
        P = batched_period_map(model, nu, share * gamma, rtol, where)
        for k in range(max_newton + 1):
            px, J = _map_and_jacobian(P, x, h)
            residual = float(np.linalg.norm(px - x) / max(np.linalg.norm(x), 1e-3))
            if residual < tol:
                break
            if k == max_newton:
                raise SolverError(f"{where}: the periodic steady motion was not found in "
                                  f"{max_newton} Newton steps at {share:.2f} of the torque "
                                  f"(period residual {residual:.1e})")
            x = x + np.linalg.solve(np.eye(len(x)) - J, px - x)
            steps += 1
    _, J = _map_and_jacobian(P, x, h)
    _, J2 = _map_and_jacobian(P, x, 2 * h)
    w, X = np.linalg.eig(J)
    order = np.argsort(-np.abs(w))
    w, X = w[order], X[:, order]
    rho = float(np.abs(w[0]))
    err = abs(rho - float(np.max(np.abs(np.linalg.eigvals(J2))))) / 3.0
    settings = {}
    if fixed:  # the fixed steps' own error: the radius at 4/5 of the steps (order 8)
        n_steps = model.steps(nu)
        coarse = int(round(0.8 * n_steps))
        _, Jc = _map_and_jacobian(compiled_map(model, nu, gamma, coarse), x, h)
        err = max(err, abs(rho - float(np.max(np.abs(np.linalg.eigvals(Jc)))))
                  / ((n_steps / coarse) ** 8 - 1.0))
        settings["steps_per_half_turn"] = n_steps
    if exact:
        Xg = _to_bearing_angles(model, x, X)
        k = model.lateral(x, 0.0)
        orbit_deg = float(np.degrees(np.max(np.abs(np.arcsin(np.clip(k[:2], -1, 1))))))
    else:
        Xg = X
        orbit_deg = float(np.degrees(np.max(np.abs(x[:2]))))
    rest = modes_at_rest(linear)
    idx, share = dominant_modes(linear, Xg, nu, rest)
    per_tau = np.log(np.abs(w)) / math.pi
    return MultiplierResult(
        case=model.case.name, model=model.name, nu=float(nu), gamma=float(gamma),
        multipliers=w, growth_per_revolution=2.0 * math.pi * per_tau,
        growth_per_second=per_tau * nu * model.case.omega0, mode_nu_n=rest[0][idx],
        mode_index=idx, mode_share=share, error_estimate=err, liouville_error=math.nan,
        settings={"method": "shooting, central differences", "orbit_state": x.tolist(),
                  "orbit_deg": orbit_deg, "period_tau": math.pi,
                  "periodicity": residual, "newton_steps": steps, "continuation": continuation,
                  "h": h, "rtol": rtol, **settings,
                  "idealization": model.case.idealization.as_dict()})
