"""Galerkin functions of the flexible model (eqs 32-34) and the Appendix A coefficients.

The functions are the modes of a non-rotating Euler-Bernoulli beam pinned at Z = 0 and
resting on a spring at Z = 1, normalized to 1 at Z = 1 (section 4):

    Phi*(Z) = sinh(H Z) / (2 sinh H) + sin(H Z) / (2 sin H)

evaluated as ``exp(H (Z-1)) (1 - exp(-2 H Z)) / (1 - exp(-2 H))`` for the hyperbolic part,
so nothing overflows at high mode numbers. H are the positive roots of eq 34,
``H^3 (tan H - tanh H) = 2 kappa tanh H tan H`` with ``kappa = K l^3 / EI``, found on the
pole-free form ``sin H - tanh H cos H - 2 kappa tanh H sin H / H^3 = 0``.

Index convention. Every matrix here is ``[m, i]`` = (test function m, trial function i),
the order in which eq 31 multiplies ``{F_i}``: e.g. ``beta1[m, i] = int Phi_m Psi_i'''``.
Appendix A prints some non-symmetric integrals with the names of m and i the other way
round; the physics (the projection of eqs 29-30 onto Phi_m, Psi_m) fixes the order used.

Integrals use Gauss-Legendre quadrature on [0, 1]; the rule is doubled until two rules agree
to 1e-13 relative to the largest entry, and the reached estimate is stored in
``Coefficients.quadrature_error``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ujoint.errors import InputError, SolverError

QUAD_TOL = 1e-13


def _g(H, kappa):
    """Eq 34 times cos(H) / H^3: the same positive roots, no poles."""
    return np.sin(H) - np.tanh(H) * np.cos(H) - 2.0 * kappa * np.tanh(H) * np.sin(H) / H**3


def spring_roots(kappa: float, n: int) -> np.ndarray:
    """The first ``n`` positive roots H of eq 34 for the spring group ``kappa = K l^3/EI``."""
    if not (np.isfinite(kappa) and kappa > 0):
        raise InputError(f"spring group kappa = K l^3 / EI must be finite and > 0, got {kappa!r}")
    if n < 1:
        raise InputError(f"terms must be >= 1, got {n!r}")
    h_lo = min(1e-3, 0.1 * (3.0 * kappa) ** 0.25)
    roots: list[float] = []
    hi = (n + 1.5) * np.pi
    while len(roots) < n:
        grid = np.linspace(h_lo, hi, int(800 * hi / np.pi) + 2)
        vals = _g(grid, kappa)
        roots = []
        for k in np.nonzero(np.sign(vals[:-1]) * np.sign(vals[1:]) < 0)[0]:
            roots.append(brentq(_g, grid[k], grid[k + 1], args=(kappa,), xtol=1e-15, rtol=1e-15))
        hi *= 1.5
    H = np.array(roots[:n])
    if np.any(np.abs(np.sin(H)) < 1e-8):
        raise SolverError(f"eq 34 root too close to a zero of sin H (kappa = {kappa:g}): "
                          "the normalization Phi(1) of section 4 breaks down")
    return H


def mode_shape(H, Z, k: int = 0):
    """k-th Z-derivative of the normalized functions; H shape (N,), Z shape (P,) -> (N, P)."""
    H = np.asarray(H, dtype=float)[:, None]
    Z = np.asarray(Z, dtype=float)[None, :]
    e = np.exp(H * (Z - 1.0))
    em = np.exp(-2.0 * H * Z)
    den = 1.0 - np.exp(-2.0 * H)
    hyp = e * ((1.0 - em) if k % 2 == 0 else (1.0 + em)) / den  # sinh or cosh(HZ)/sinh(H)
    trig = np.sin(H * Z + 0.5 * k * np.pi) / np.sin(H)
    return 0.5 * H**k * (hyp + trig)


@dataclass(frozen=True)
class Coefficients:
    """Appendix A coefficients for N terms per plane (x plane Phi, y plane Psi)."""

    Hx: np.ndarray
    Hy: np.ndarray
    alpha1: np.ndarray
    alpha2: np.ndarray
    gamma1: np.ndarray
    gamma2: np.ndarray
    xi1: np.ndarray
    xi2: np.ndarray
    delta1: np.ndarray
    delta2: np.ndarray
    delta3: np.ndarray
    delta4: np.ndarray
    beta1: np.ndarray
    beta2: np.ndarray
    lambda1: np.ndarray
    lambda2: np.ndarray
    lambda3: np.ndarray
    lambda4: np.ndarray
    dphi0: np.ndarray  # Phi_m'(0), the forcing vector
    dpsi0: np.ndarray
    dphi1: np.ndarray  # Phi_m'(1), Psi_m'(1): end slopes at the bearing (torque end terms)
    dpsi1: np.ndarray
    # weak-form integrals (not in Appendix A) of the consistent torque and material damping:
    # mu1[m, i] = int Phi_m'' Psi_i',  mu2[m, i] = int Psi_m'' Phi_i',
    # kappa11 = int Phi_m'' Phi_i'', kappa12 = int Phi_m'' Psi_i'', kappa21, kappa22 alike
    mu1: np.ndarray
    mu2: np.ndarray
    kappa11: np.ndarray
    kappa12: np.ndarray
    kappa21: np.ndarray
    kappa22: np.ndarray
    # boundary terms A_m(1) B_i'(1) that turn lambda into the weak form -int A_m' B_i'
    bnd1: np.ndarray
    bnd2: np.ndarray
    bnd3: np.ndarray
    bnd4: np.ndarray
    quadrature_error: float

    @property
    def n(self) -> int:
        return len(self.Hx)


def _gauss(npts):
    x, w = np.polynomial.legendre.leggauss(npts)
    return 0.5 * (x + 1.0), 0.5 * w


def _integrals(Hx, Hy, npts):
    Z, w = _gauss(npts)
    P = [mode_shape(Hx, Z, k) for k in range(5)]
    S = [mode_shape(Hy, Z, k) for k in range(5)]

    def inner(A, B):  # [m, i] = int A_m B_i
        return (A * w) @ B.T

    return {
        "alpha1": inner(P[0], P[4]),
        "alpha2": inner(S[0], S[4]),
        "gamma1": inner(P[0], P[0]),
        "gamma2": inner(S[0], S[0]),
        "beta1": inner(P[0], S[3]),
        "beta2": inner(S[0], P[3]),
        "lambda1": inner(P[0], P[2]),
        "lambda2": inner(S[0], S[2]),
        "lambda3": inner(P[0], S[2]),
        "lambda4": inner(S[0], P[2]),
        "mu1": inner(P[2], S[1]),
        "mu2": inner(S[2], P[1]),
        "kappa11": inner(P[2], P[2]),
        "kappa12": inner(P[2], S[2]),
        "kappa21": inner(S[2], P[2]),
        "kappa22": inner(S[2], S[2]),
    }


def coefficients(kappa_x: float, kappa_y: float, n: int) -> Coefficients:
    """Every Appendix A coefficient for ``n`` terms per plane."""
    Hx, Hy = spring_roots(kappa_x, n), spring_roots(kappa_y, n)
    npts = 32
    prev = _integrals(Hx, Hy, npts)
    while True:
        npts *= 2
        cur = _integrals(Hx, Hy, npts)
        err = max(np.max(np.abs(cur[k] - prev[k])) / np.max(np.abs(cur[k])) for k in cur)
        if err < QUAD_TOL:
            break
        if npts > 4096:
            raise SolverError(f"Galerkin quadrature did not converge (error {err:.1e}, N = {n})")
        prev = cur
    one, zero = np.array([1.0]), np.array([0.0])
    p1, s1 = mode_shape(Hx, one)[:, 0], mode_shape(Hy, one)[:, 0]
    dp1, ds1 = mode_shape(Hx, one, 1)[:, 0], mode_shape(Hy, one, 1)[:, 0]
    dp0, ds0 = mode_shape(Hx, zero, 1)[:, 0], mode_shape(Hy, zero, 1)[:, 0]
    return Coefficients(
        Hx=Hx,
        Hy=Hy,
        xi1=np.outer(p1, p1),
        xi2=np.outer(s1, s1),
        delta1=0.5 * np.outer(dp0, dp0),
        delta2=0.5 * np.outer(ds0, dp0),
        delta3=0.5 * np.outer(dp0, ds0),
        delta4=0.5 * np.outer(ds0, ds0),
        dphi0=dp0,
        dpsi0=ds0,
        dphi1=dp1,
        dpsi1=ds1,
        bnd1=np.outer(p1, dp1),
        bnd2=np.outer(s1, ds1),
        bnd3=np.outer(p1, ds1),
        bnd4=np.outer(s1, dp1),
        quadrature_error=float(err),
        **cur,
    )
