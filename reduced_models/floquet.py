"""Floquet engine: monodromy matrices of periodic second-order systems, batched over a grid.

A :class:`HillSystem` is a batch of P systems ``q'' + C(tau) q' + K(tau) q = 0`` with

    K(tau) = sum_k fK_k(tau) K_k,   C(tau) = sum_k fC_k(tau) C_k,   period T,

where the scalar functions are shared by the whole batch (they are the joint's p1, p2,
sin 2tau, cos 2tau) and only the matrices differ from point to point. The monodromy matrix
``S = X(T)`` of ``x = (q, q')`` from ``X(0) = I`` is integrated for all points at once with a
fixed-step explicit Runge-Kutta method of order 8 (the Dormand-Prince 8(5,3) tableau, 12
stages; scipy's coefficients) in Nystrom form. One stage costs two batched products
``K Y1`` and ``C Y2`` (the first-order matrix is never formed), so there is no Python loop
per grid point. With numba installed the same arithmetic runs compiled, one point per
iteration of a parallel loop (:mod:`_floquet_kernel`); ``UJOINT_FLOQUET=numpy`` forces the
numpy form.

Step size. The error of an order-8 step depends on ``h w`` with w the highest frequency
present (per unit tau), which grows like nu_n / nu at low speed. Each point gets
``steps >= T w / h_omega`` (``h_omega = 0.35`` by default, at least 32 steps, rounded up to a
multiple of 8) with w from :meth:`HillSystem.frequency_bound`; points with equal step
counts are integrated together.

Error estimate. For every step-count group a sample of points is integrated again with
about 4/5 of the steps; ``|rho_h - rho_coarse| / ((h_coarse / h)^8 - 1)`` estimates the error of the
spectral radius (``FloquetResult.error_estimate``, the largest over the samples).

Check. Liouville's formula ``det S = exp(int_0^T tr A) = exp(-int_0^T tr C)`` is evaluated
at every point (``FloquetResult.liouville_error``, relative).
"""

from __future__ import annotations

import os
import warnings
from dataclasses import dataclass
from typing import Callable

import numpy as np

from ujoint.errors import InputError, SolverError
from ujoint.results import Result

from ._tableau import N_STAGES as _NS
from ._tableau import A as _A
from ._tableau import B as _B
from ._tableau import C as _C

ORDER = 8
MAX_STEPS = 50_000  # per period; beyond this the point is too slow (nu far below the modes)
CHUNK_BYTES = 16e6  # size of the stored stage accelerations per batch (fits the caches)


@dataclass
class HillSystem:
    """A batch of periodic second-order systems (see module docstring).

    ``K``: (nK, P, n, n) matrices, ``fK(tau)`` -> (nK,) + tau.shape weights; same for C.
    The integrator calls the functions with an array of node times of shape
    (steps, stages): each row is one step, so a piecewise-constant coefficient whose
    switches fall on step boundaries (step counts are multiples of 8) can take one value
    per row and stay exact.
    """

    K: np.ndarray
    fK: Callable[[np.ndarray], np.ndarray]
    C: np.ndarray
    fC: Callable[[np.ndarray], np.ndarray]
    period: float

    def __post_init__(self):
        self.K = np.asarray(self.K, dtype=float)
        self.C = np.asarray(self.C, dtype=float)
        if self.K.ndim != 4 or self.C.ndim != 4 or self.K.shape[1:] != self.C.shape[1:]:
            raise InputError("HillSystem: K and C must have shapes (nK, P, n, n) and (nC, P, n, n)")
        if not (np.isfinite(self.period) and self.period > 0):
            raise InputError(f"HillSystem: period must be > 0, got {self.period!r}")

    @property
    def n_points(self) -> int:
        return self.K.shape[1]

    @property
    def n_dof(self) -> int:
        return self.K.shape[2]

    def take(self, idx) -> "HillSystem":
        return HillSystem(self.K[:, idx], self.fK, self.C[:, idx], self.fC, self.period)

    def frequency_bound(self) -> np.ndarray:
        """Highest frequency per unit tau at each point: the largest |eigenvalue| of the
        period-averaged first-order matrix, plus a bound on the shift the periodic parts
        can cause (``||dK|| / 2w + ||dC||``, dK, dC the largest deviations from the mean)."""
        s = np.linspace(0.0, self.period, 65)
        fk, fc = self.fK(s), self.fC(s)
        mk, mc = fk.mean(axis=1), fc.mean(axis=1)
        dk = np.max(np.abs(fk - mk[:, None]), axis=1)
        dc = np.max(np.abs(fc - mc[:, None]), axis=1)
        n = self.n_dof
        Kbar = np.einsum("k,kpij->pij", mk, self.K)
        Cbar = np.einsum("k,kpij->pij", mc, self.C)
        A = np.zeros((self.n_points, 2 * n, 2 * n))
        A[:, :n, n:] = np.eye(n)
        A[:, n:, :n] = -Kbar
        A[:, n:, n:] = -Cbar
        w = np.max(np.abs(np.linalg.eigvals(A)), axis=1)
        dK = np.einsum("k,kp->p", dk, np.linalg.norm(self.K, axis=(2, 3)))
        dC = np.einsum("k,kp->p", dc, np.linalg.norm(self.C, axis=(2, 3)))
        return w + dK / (2 * np.maximum(w, 1e-300)) + dC + np.sqrt(dK) * (w < 1e-12)

    def trace_integral(self) -> np.ndarray:
        """int_0^T tr A dtau = -int_0^T tr C dtau, by 128-point Gauss-Legendre."""
        x, w = np.polynomial.legendre.leggauss(128)
        s = 0.5 * self.period * (x + 1.0)
        mean = 0.5 * self.period * (self.fC(s) @ w)  # (nC,)
        return -np.einsum("k,kp->p", mean, np.trace(self.C, axis1=2, axis2=3))


_KERNEL_FAILED = False


def _kernel():
    """The compiled kernel, or None (numba missing, or UJOINT_FLOQUET=numpy)."""
    if os.environ.get("UJOINT_FLOQUET", "").lower() == "numpy":
        return None
    try:
        from ._floquet_kernel import monodromy_kernel
    except ImportError:
        return None
    return monodromy_kernel


def _stage_weights(sys: HillSystem, steps: int):
    """Step h and the coefficient weights at every stage node: (nK|nC, steps, stages)."""
    h = sys.period / steps
    taus = (np.arange(steps)[:, None] + _C[None, :]) * h
    wK = np.ascontiguousarray(np.reshape(sys.fK(taus), (sys.K.shape[0], steps, _NS)), float)
    wC = np.ascontiguousarray(np.reshape(sys.fC(taus), (sys.C.shape[0], steps, _NS)), float)
    return h, wK, wC


def _monodromy_fixed(sys: HillSystem, steps: int) -> np.ndarray:
    """S for every point of ``sys`` with ``steps`` equal DOP853 steps; (P, 2n, 2n).

    Uses the compiled kernel when available (same arithmetic, all cores), else numpy.
    """
    global _KERNEL_FAILED
    kernel = None if _KERNEL_FAILED else _kernel()
    if kernel is not None:
        h, wK, wC = _stage_weights(sys, steps)
        try:
            return kernel(np.ascontiguousarray(sys.K.transpose(1, 0, 2, 3)),
                          np.ascontiguousarray(sys.C.transpose(1, 0, 2, 3)), wK, wC, h, steps,
                          _A, _A @ _A, _B, _B @ _A, _C)
        except Exception as exc:  # a compiler problem must not stop the analysis
            _KERNEL_FAILED = True
            warnings.warn(f"compiled Floquet kernel unavailable ({exc}); using numpy", RuntimeWarning)
    return _monodromy_numpy(sys, steps)


def _monodromy_numpy(sys: HillSystem, steps: int) -> np.ndarray:
    """The numpy form of :func:`_monodromy_fixed` (the reference; no compiler needed).

    Written in Runge-Kutta-Nystrom form: for ``q'' = g`` the first-order stages satisfy
    ``Z1_s = Y1 + h c_s Y2 + h^2 sum_j (A^2)_sj g_j`` and ``Z2_s = Y2 + h sum_j A_sj g_j``, so
    only the accelerations g_j (half of each stage) are stored and combined.
    """
    P, n = sys.n_points, sys.n_dof
    nK, nC = sys.K.shape[0], sys.C.shape[0]
    Kflat = np.ascontiguousarray(sys.K).reshape(nK, P * n * n)
    Cflat = np.ascontiguousarray(sys.C).reshape(nC, P * n * n)
    h, wK, wC = _stage_weights(sys, steps)
    A2 = _A @ _A
    # r_s = [K C] [Z1; Z2] = -g_s is stored, so the combination weights carry the sign
    coef = [-np.stack([h * _A[s, :s], h * h * A2[s, :s]]) for s in range(_NS)]
    bA = -h * h * (_B @ _A)
    bB = -h * _B
    Y = np.zeros((P, 2 * n, 2 * n))
    Y[:, np.arange(2 * n), np.arange(2 * n)] = 1.0
    Y1, Y2 = Y[:, :n], Y[:, n:]
    Z = np.empty_like(Y)
    KC = np.empty((P, n, 2 * n))
    r = np.empty((_NS, P, n, 2 * n))
    for j in range(steps):
        for s in range(_NS):
            if s == 0:
                Zs = Y
            else:
                d2, d1 = np.tensordot(coef[s], r[:s], axes=(1, 0))
                np.add(Y1, d1, out=Z[:, :n])
                Z[:, :n] += (h * _C[s]) * Y2
                np.add(Y2, d2, out=Z[:, n:])
                Zs = Z
            KC[:, :, :n] = (wK[:, j, s] @ Kflat).reshape(P, n, n)
            KC[:, :, n:] = (wC[:, j, s] @ Cflat).reshape(P, n, n)
            np.matmul(KC, Zs, out=r[s])
        Y1 += h * Y2
        Y1 += np.tensordot(bA, r, axes=(0, 0))
        Y2 += np.tensordot(bB, r, axes=(0, 0))
    return Y


@dataclass
class FloquetResult(Result):
    """The engine's batch result: P points of one :class:`HillSystem` (no plot: the points
    are whatever the caller chose)."""

    multipliers: np.ndarray  # (P, 2n) complex, sorted by modulus, descending
    spectral_radius: np.ndarray  # (P,)
    steps: np.ndarray  # (P,) steps per period used
    error_estimate: float  # estimated absolute error of the spectral radius
    liouville_error: np.ndarray  # (P,) relative error of det S against Liouville's formula
    period: float
    monodromy: np.ndarray | None = None
    # (P,) each point's own error estimate, where the engine gives one (the decoupled
    # engine's bound of its neglected coupling plus the sampled integration error)
    point_error: np.ndarray | None = None

    def _view(self):
        rho = self.spectral_radius
        return {"points": int(len(rho)), "max_spectral_radius": float(np.max(rho)) if len(rho)
                else None, "error_estimate": self.error_estimate, "period": self.period}

    @property
    def growth_per_unit_tau(self) -> np.ndarray:
        """Floquet exponent ln(rho) / T (per unit tau)."""
        return np.log(self.spectral_radius) / self.period

    def growth_per_revolution(self) -> np.ndarray:
        """e-folds per driving revolution (2 pi in tau)."""
        return 2.0 * np.pi * self.growth_per_unit_tau


def sorted_checked(mult, log_det, sys: HillSystem, liouville_tol, who: str, floor=None):
    """Multipliers sorted by modulus (descending) and the relative Liouville error
    ``|exp(log det S - int tr A) - 1|`` per point (``log_det``: (P,) real); a SolverError
    naming ``who`` and the worst point when it exceeds ``liouville_tol``, or at a point
    whose determinant round-off ``floor`` (P,) is larger, that floor (times 10).

    The floor matters only far inside a flutter region: a determinant computed from a
    matrix of condition number kappa carries a relative round-off of about eps kappa, and
    with multipliers of 1e5 and 1e-5 in one block that is 1e-6 whatever the integration
    did."""
    order = np.argsort(-np.abs(mult), axis=1)
    mult = np.take_along_axis(mult, order, axis=1)
    liou = np.abs(np.exp(log_det - sys.trace_integral()) - 1.0)
    if liouville_tol is not None:
        limit = np.full(len(liou), float(liouville_tol))
        if floor is not None:
            limit = np.maximum(limit, 10.0 * floor)
        if np.any(~(liou <= limit)):
            worst = int(np.argmax(liou / limit))
            raise SolverError(f"{who}: Liouville check failed at point {worst} "
                              f"(relative error {liou[worst]:.1e} > {limit[worst]:.1e})")
    return mult, liou


def _check_finite(S, idx):
    bad = ~np.isfinite(S).all(axis=(1, 2))
    if np.any(bad):
        raise SolverError(f"Floquet engine: the monodromy matrix of point {int(idx[np.argmax(bad)])}"
                          " overflowed (growth beyond 1e308 in one period: torque far too high "
                          "for this model, or a step too large); no result")


def step_counts(sys: HillSystem, h_omega: float = 0.35, min_steps: int = 32,
                max_steps: int = MAX_STEPS) -> np.ndarray:
    """Steps per period for every point: ``T w / h_omega``, at least ``min_steps``, a
    multiple of 8."""
    with np.errstate(over="ignore", invalid="ignore"):
        need = np.maximum(sys.period * sys.frequency_bound() / h_omega, min_steps)
    bad = ~(need <= max_steps)  # also catches inf and nan from extreme coefficients
    if np.any(bad):
        worst = int(np.argmax(bad))
        many = f"{need[worst]:.3g}" if np.isfinite(need[worst]) else "unboundedly many"
        raise InputError(f"Floquet engine: point {worst} needs {many} steps per "
                         f"period (at most {max_steps}); its speed is too low, or its torque "
                         "too high, against its natural frequencies")
    return (8 * np.ceil(need / 8)).astype(int)


def monodromy(sys: HillSystem, h_omega: float = 0.35, min_steps: int = 32, n_check: int = 16,
              keep_matrices: bool = False, liouville_tol: float | None = 1e-8,
              max_steps: int = MAX_STEPS) -> FloquetResult:
    """Monodromy matrices, multipliers and spectral radius of every point of ``sys``."""
    if not (0 < h_omega <= 2):
        raise InputError(f"h_omega must lie in (0, 2], got {h_omega!r}")
    P, n = sys.n_points, sys.n_dof
    steps = step_counts(sys, h_omega, min_steps, max_steps)
    chunk = max(64, int(CHUNK_BYTES / (_NS * n * 2 * n * 8)))
    # groups of similar step counts share one integration (round up within 6 %)
    levels = np.unique(steps)
    merged = []
    for s in levels:
        if merged and s <= merged[-1][0] * 1.06:
            merged[-1][1].append(s)
        else:
            merged.append([s, [s]])
    S = np.empty((P, 2 * n, 2 * n))
    used = np.empty(P, dtype=int)
    err = 0.0
    for _, members in merged:
        top = max(members)
        idx = np.nonzero(np.isin(steps, members))[0]
        used[idx] = top
        for c0 in range(0, len(idx), chunk):
            part = idx[c0:c0 + chunk]
            S[part] = _monodromy_fixed(sys.take(part), top)
        _check_finite(S[idx], idx)
        if n_check:
            pick = idx[np.unique(np.linspace(0, len(idx) - 1, min(n_check, len(idx))).astype(int))]
            coarse_steps = min(int(8 * np.ceil(0.8 * top / 8)), top - 8)
            Sc = _monodromy_fixed(sys.take(pick), coarse_steps)
            _check_finite(Sc, pick)
            rf = np.max(np.abs(np.linalg.eigvals(S[pick])), axis=1)
            rc = np.max(np.abs(np.linalg.eigvals(Sc)), axis=1)
            ratio = (top / coarse_steps) ** ORDER - 1.0
            err = max(err, float(np.max(np.abs(rf - rc)) / ratio))
    mult = np.linalg.eigvals(S)
    order = np.argsort(-np.abs(mult), axis=1)
    mult = np.take_along_axis(mult, order, axis=1)
    expected = np.exp(sys.trace_integral())
    liou = np.abs(np.linalg.det(S) - expected) / expected
    if liouville_tol is not None and np.max(liou) > liouville_tol:
        worst = int(np.argmax(liou))
        raise SolverError(f"Floquet engine: Liouville check failed at point {worst} "
                          f"(relative error {liou[worst]:.1e} > {liouville_tol:g})")
    return FloquetResult(
        multipliers=mult,
        spectral_radius=np.abs(mult[:, 0]),
        steps=used,
        error_estimate=err,
        liouville_error=liou,
        period=sys.period,
        monodromy=S if keep_matrices else None,
    )
