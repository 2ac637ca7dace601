"""Direct integration of any reduced model (sections 7-8): free and forced response.

Two methods, both on scipy's DOP853 (explicit Runge-Kutta of order 8, dense output of
order 7) at the user's relative tolerance ``rtol``:

* ``"dop853"``: integrate ``x' = model.rhs(nu, Gamma)(tau, x)`` over the whole run. Any model.
* ``"period-map"`` (default for linear models): the coefficients have period pi, so one
  integration of the fundamental matrix and of a particular solution over one period
  gives the exact affine maps ``x(k pi + s) = Phi(s) x(k pi) + p(s)`` at every output
  instant s of a period; the run is then repeated matrix-vector products. Same accuracy
  per period as the first method, independent of run length in cost (the flexible model
  over 1500 revolutions: ~1 s instead of minutes). The two methods are checked against
  each other in the tests.

Output is sampled ``samples_per_rev`` (even) times per driving revolution.

A solver failure, a non-finite state, or (non-linear model) gamma reaching the Euler-angle
singularity at 90 degrees raises :class:`ujoint.errors.SolverError`; no partial result is
returned as success.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from ujoint import progress
from ujoint.cases import check_nu
from ujoint.config import check_memory
from ujoint.errors import InputError, SolverError
from ujoint.results import ResponseResult

from .system import LinearModel


def _where(model, nu, gamma):
    """Names the case, model and operating point in every solver error."""
    return f"{model.case.name}, {model.name}, nu = {nu:g}, Gamma = {gamma:g}"


def one_period(model, nu, gamma, rtol, atol, s=(0.0, np.pi)):
    """(Phi, p) of a linear periodic model at the instants ``s`` of its first period
    (ending at pi): ``x(s) = Phi(s) x(0) + p(s)``, the fundamental matrix and the forced
    solution from rest in one integration, and the integrator's function evaluations."""
    n = 2 * model.n_dof
    f = model.rhs(nu, gamma, columns=n)
    Y0 = np.hstack([np.eye(n), np.zeros((n, 1))]).ravel()
    sol = solve_ivp(f, (0.0, np.pi), Y0, method="DOP853", rtol=rtol, atol=atol, t_eval=s)
    if not sol.success:
        raise SolverError(f"{_where(model, nu, gamma)}: one-period integration failed: "
                          f"{sol.message}")
    Y = sol.y.T.reshape(len(s), n, n + 1)
    return Y[:, :, :n], Y[:, :, n], int(sol.nfev)


def _period_map(model, nu, gamma, x0, revolutions, samples_per_rev, rtol, atol):
    """Response of a linear periodic model by repeated one-period affine maps."""
    n = 2 * model.n_dof
    per = samples_per_rev // 2  # output instants per coefficient period pi
    s = np.linspace(0.0, np.pi, per + 1)
    Phi, p, nfev = one_period(model, nu, gamma, rtol, atol, s)
    n_periods = int(np.ceil(2.0 * revolutions))
    starts = np.empty((n_periods, n))
    x = x0.copy()
    for k in range(n_periods):
        starts[k] = x
        x = Phi[-1] @ x + p[-1]
    # samples j = 0..per-1 of every period, then the final instant
    body = np.einsum("jab,kb->kja", Phi[:-1], starts) + p[None, :-1]
    xs = np.concatenate([body.reshape(-1, n), x[None]], axis=0).T
    m = int(round(samples_per_rev * revolutions)) + 1
    return np.arange(xs.shape[1])[:m] * (np.pi / per), xs[:, :m], nfev


def simulate(model, nu: float, gamma: float, revolutions: float, x0=None, *, rtol: float = 1e-8,
             atol: float = 1e-11, samples_per_rev: int = 64, stations=(0.5, 1.0),
             method: str = "auto") -> ResponseResult:
    """Integrate ``model`` at (nu, Gamma) from ``x0`` (default zero) over ``revolutions``.

    ``method``: ``"auto"`` (period-map for linear models, dop853 otherwise), ``"period-map"``
    or ``"dop853"``.
    """
    check_nu(nu)
    if not np.isfinite(revolutions) or revolutions <= 0:
        raise InputError(f"revolutions must be finite and > 0, got {revolutions!r}")
    if not np.isfinite(gamma) or gamma < 0:
        raise InputError(f"gamma must be finite and >= 0, got {gamma!r}")
    if not (0 < rtol < 1):
        raise InputError(f"rtol must lie in (0, 1), got {rtol!r}")
    if samples_per_rev < 2 or samples_per_rev % 2:
        raise InputError(f"samples_per_rev must be an even integer >= 2, got {samples_per_rev!r}")
    n = 2 * model.n_dof
    # states, outputs and the integrator's dense output, all at the sample rate or finer
    check_memory(samples_per_rev * revolutions * (3 * n + 2 * len(stations) + 4) * 8,
                 f"simulate: {revolutions:g} revolutions of {model.name}", "fewer revolutions")
    if x0 is None:  # from rest (a model whose zero state is not rest says what rest is)
        x0 = model.at_rest() if hasattr(model, "at_rest") else np.zeros(n)
    x0 = np.asarray(x0, dtype=float)
    if x0.shape != (n,):
        raise InputError(f"initial state must have {n} entries for {model.name}, got {x0.shape}")
    if method == "auto":
        method = "period-map" if isinstance(model, LinearModel) else "dop853"
    if method not in ("period-map", "dop853"):
        raise InputError(f"method must be 'auto', 'period-map' or 'dop853', got {method!r}")
    if method == "period-map":
        if not isinstance(model, LinearModel):
            raise InputError(f"method 'period-map' needs a linear model, not {model.name}")
        tau, x, nfev = _period_map(model, nu, gamma, x0, revolutions, samples_per_rev, rtol, atol)
        return _result(model, nu, gamma, tau, x, stations, rtol, atol, method, nfev)
    f = model.rhs(nu, gamma)
    tau_end = 2.0 * np.pi * revolutions
    events = []
    validity = getattr(model, "validity", None)  # models with a singular domain edge
    if validity is not None:
        def singular(tau, x):
            return validity(tau, x)
        singular.terminal = True
        events.append(singular)
    bar = progress.Tracker(round(revolutions), f"{model.name} nu={nu:g}", "rev")

    def f_tracked(tau, x):
        bar.to(tau / (2.0 * np.pi))
        return f(tau, x)

    with bar:
        sol = solve_ivp(f_tracked if progress.enabled() else f, (0.0, tau_end), x0,
                        method="DOP853", rtol=rtol, atol=atol, dense_output=True,
                        events=events or None)
    where = _where(model, nu, gamma)
    if sol.status == 1:
        raise SolverError(f"{where}: at revolution {sol.t[-1] / 2 / np.pi:.2f} "
                          f"{model.validity_message}; no result")
    if not sol.success:
        raise SolverError(f"{where}: integrator failed at revolution "
                          f"{sol.t[-1] / 2 / np.pi:.2f}: {sol.message}")
    tau = np.linspace(0.0, tau_end, int(round(samples_per_rev * revolutions)) + 1)
    return _result(model, nu, gamma, tau, sol.sol(tau), stations, rtol, atol, method, sol.nfev)


def _result(model, nu, gamma, tau, x, stations, rtol, atol, method, nfev):
    if not np.all(np.isfinite(x)):
        raise SolverError(f"{_where(model, nu, gamma)}: non-finite state; no result")
    outputs = (model.observe(x, stations, tau=tau, nu=nu, gamma=gamma)
               if getattr(model, "observes_time", False) else model.observe(x, stations))
    return ResponseResult(
        case=model.case.name, model=model.name, nu=float(nu), gamma=float(gamma), tau=tau, x=x,
        outputs=outputs,
        settings={"rtol": rtol, "atol": atol, "method": method, "nfev": int(nfev)},
    )
