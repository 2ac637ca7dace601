"""Floquet multipliers of a non-linear reduced model about its periodic steady motion.

Eq 21 is the linearization of eqs 19-20 about the undeflected shaft. With an angled joint
(alpha0, delta0 != 0) the undeflected shaft is not a solution of eqs 19-20: the torque's
moment through the bent joint deflects the shaft (a mean offset plus a 2 Omega part), and
the shaft's stability is that of the periodic motion it actually runs in. This module
finds that motion and its multipliers for any model with ``rhs(nu, gamma)(tau, x)`` whose
forcing has period pi in tau (the non-linear rigid model of eqs 19-20), or with a
``half_turn_map`` of its own (the exact Hooke joint of :mod:`.hooke_exact`):

1. **Shooting.** The period map ``P(x)`` is one DOP853 integration over ``[0, pi]``; its
   Jacobian ``J`` by central differences (step ``h``). Newton on ``P(x) = x``,
   ``x <- x + (I - J)^-1 (P(x) - x)``, until the period residual is below ``tol`` (relative
   to the orbit's size, or to 1e-3 for an orbit smaller than that), continued in the torque from
   the unloaded shaft (``continuation`` stages) so that it follows the small steady motion
   and does not jump to a large resonant one.
2. **Multipliers.** The eigenvalues of ``J`` at the fixed point: growth per revolution
   ``2 ln|sigma|``, each named by the at-rest mode of ``linear`` (default: the linear rigid
   model of the same case) that dominates its eigenvector
   (:func:`.frequencies.dominant_modes`). Error estimate: the spectral radius from the
   Jacobian at ``h`` against ``2 h`` (central differences are second order in h).

It is the reduced models' independent counterpart of :func:`multibody.floquet.period_map`
about the multibody model's steady motion.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ujoint.cases import check_nu
from ujoint.errors import InputError, SolverError
from ujoint.results import MultiplierResult

from .frequencies import dominant_modes, modes_at_rest


def _map(model, nu, gamma, rtol, atol, where):
    """(P, period, start): the period map of ``model``'s state, its period in tau and the
    state the search starts from. A model with ``half_turn_map`` (the exact Hooke joint,
    whose joint angles repeat only after a full turn) gives its own map of the bearing
    end's state; otherwise one integration of ``rhs`` over pi."""
    if hasattr(model, "half_turn_map"):
        return model.half_turn_map(nu, gamma, rtol, atol), math.pi, np.zeros(4)
    f = model.rhs(nu, gamma)

    def P(x):
        sol = solve_ivp(f, (0.0, math.pi), x, method="DOP853", rtol=rtol, atol=atol)
        if not sol.success:
            raise SolverError(f"{where}: one-period integration failed: {sol.message}")
        return sol.y[:, -1]

    return P, math.pi, np.zeros(2 * model.n_dof)


def _jacobian(P, x, h):
    n = len(x)
    J = np.empty((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = h
        J[:, j] = (P(x + e) - P(x - e)) / (2 * h)
    return J


def orbit_multipliers(model, nu: float, gamma: float, linear=None, h: float = 1e-6,
                      rtol: float = 1e-11, tol: float = 1e-8, max_newton: int = 10,
                      continuation: int = 4) -> MultiplierResult:
    """Multipliers of ``model`` about its periodic steady motion at (nu, Gamma) (see the
    module docstring). ``settings`` of the result holds the orbit (``orbit_state``: the
    state at tau = 0, ``orbit_deg``: its largest angle), the period residual and the Newton
    steps."""
    check_nu(nu)
    if not (math.isfinite(gamma) and gamma >= 0):
        raise InputError(f"gamma must be finite and >= 0, got {gamma!r}")
    if linear is None and tuple(getattr(model, "dof_names", ())) == ("gamma", "beta"):
        from .rigid import RigidLinear

        linear = RigidLinear(model.case)
    where = f"{model.case.name}, {model.name}, nu = {nu:g}, Gamma = {gamma:g}"
    atol = 1e-14
    # continuation in the torque from the unloaded shaft (whose steady motion is the
    # undeflected one), so that Newton follows the small steady motion
    steps = 0
    x = None
    for share in np.linspace(0.0, 1.0, continuation + 1)[1:]:
        P, T, start = _map(model, nu, share * gamma, rtol, atol, where)
        x = start if x is None else x
        n = len(x)
        for k in range(max_newton + 1):
            px = P(x)
            residual = float(np.linalg.norm(px - x) / max(np.linalg.norm(x), 1e-3))
            if residual < tol:
                break
            if k == max_newton:
                raise SolverError(f"{where}: the periodic steady motion was not found in "
                                  f"{max_newton} Newton steps at {share:.2f} of the torque "
                                  f"(period residual {residual:.1e})")
            x = x + np.linalg.solve(np.eye(n) - _jacobian(P, x, h), px - x)
            steps += 1
    J = _jacobian(P, x, h)
    J2 = _jacobian(P, x, 2 * h)
    w, X = np.linalg.eig(J)
    order = np.argsort(-np.abs(w))
    w, X = w[order], X[:, order]
    if linear:
        rest = modes_at_rest(linear)
        idx, share = dominant_modes(linear, X, nu, rest)
        nu_n = rest[0][idx]
    else:  # coordinates unlike the linear models': the multipliers are not named
        idx, share, nu_n = np.full(len(w), -1), np.full(len(w), np.nan), np.full(len(w), np.nan)
    rho = float(np.abs(w[0]))
    err = abs(rho - float(np.max(np.abs(np.linalg.eigvals(J2))))) / 3.0
    per_tau = np.log(np.abs(w)) / T
    return MultiplierResult(
        case=model.case.name, model=model.name, nu=float(nu), gamma=float(gamma),
        multipliers=w, growth_per_revolution=2.0 * math.pi * per_tau,
        growth_per_second=per_tau * nu * model.case.omega0, mode_nu_n=nu_n,
        mode_index=idx, mode_share=share, error_estimate=err, liouville_error=math.nan,
        settings={"method": "shooting, central differences", "orbit_state": x.tolist(),
                  "orbit_deg": float(np.degrees(np.max(np.abs(x[:2])))),
                  "period_tau": T,
                  "periodicity": residual, "newton_steps": steps, "continuation": continuation,
                  "h": h, "rtol": rtol})
