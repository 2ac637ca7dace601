"""Galerkin functions and Appendix A coefficients against an independent mpmath quadrature."""

import mpmath as mp
import numpy as np
import pytest

from reduced_models import galerkin as gk


def eq34(H, kappa):
    """Eq 34 as printed (tan form), divided by H^3 for scale."""
    return (mp.tan(H) - mp.tanh(H)) - 2 * kappa * mp.tanh(H) * mp.tan(H) / H**3


@pytest.mark.parametrize("kappa", [1e-4, 0.1439, 0.4678, 5.0, 200.0])
def test_roots_solve_eq34(kappa):
    H = gk.spring_roots(kappa, 6)
    assert np.all(np.diff(H) > 0)
    for h in H:
        scale = abs(mp.tan(h)) + abs(mp.tanh(h)) + 1
        assert abs(eq34(mp.mpf(h), kappa)) < 1e-12 * scale
    # the first root is the rigid-like mode H^4 ~ 3 kappa for a soft spring
    if kappa < 1e-3:
        assert H[0] ** 4 == pytest.approx(3 * kappa, rel=1e-3)
    # high roots approach the pinned-free values (n + 1/4) pi for soft springs
    if kappa < 1:
        assert H[-1] == pytest.approx((5 + 0.25) * np.pi, rel=2e-2)


def test_mode_shapes_satisfy_boundary_conditions():
    kappa = 0.4678
    H = gk.spring_roots(kappa, 8)
    Z0, Z1 = np.array([0.0]), np.array([1.0])
    assert np.allclose(gk.mode_shape(H, Z0, 0), 0, atol=1e-12)
    assert np.allclose(gk.mode_shape(H, Z0, 2) / H[:, None] ** 2, 0, atol=1e-12)
    assert np.allclose(gk.mode_shape(H, Z1, 0), 1, rtol=1e-14)
    assert np.allclose(gk.mode_shape(H, Z1, 2) / H[:, None] ** 2, 0, atol=1e-11)
    # EI u''' = K u at the spring: Phi'''(1) = kappa Phi(1)
    assert np.allclose(gk.mode_shape(H, Z1, 3) / H[:, None] ** 3, kappa / H[:, None] ** 3, atol=1e-11)
    Z = np.linspace(0, 1, 11)
    assert np.allclose(gk.mode_shape(H, Z, 4), H[:, None] ** 4 * gk.mode_shape(H, Z, 0), rtol=1e-9,
                       atol=1e-9 * H[:, None] ** 4)


def test_no_overflow_at_high_mode_numbers():
    c = gk.coefficients(0.4678, 0.1439, 40)
    for name in ("gamma1", "alpha1", "beta1", "lambda3"):
        assert np.all(np.isfinite(getattr(c, name)))
    assert c.quadrature_error < 1e-10


def _mp_shape(H, k):
    """k-th derivative of Phi(Z) / Phi(1) with Phi = sinh(HZ) + sinh(H)/sin(H) sin(HZ)."""
    H = mp.mpf(H)
    r = mp.sinh(H) / mp.sin(H)
    norm = mp.sinh(H) + r * mp.sin(H)
    hyp = mp.sinh if k % 2 == 0 else mp.cosh
    sgn = [1, 1, -1, -1][k % 4]
    trig = mp.sin if k % 2 == 0 else mp.cos
    return lambda Z: H**k * (hyp(H * Z) + sgn * r * trig(H * Z)) / norm


@pytest.fixture(scope="module")
def brute():
    mp.mp.dps = 30
    kx, ky, n = 0.4678, 0.1439, 3
    ours = gk.coefficients(kx, ky, n)
    P = [[_mp_shape(h, k) for k in range(5)] for h in ours.Hx]
    S = [[_mp_shape(h, k) for k in range(5)] for h in ours.Hy]

    def mat(A, ka, B, kb):
        return np.array([[float(mp.quad(lambda z: A[m][ka](z) * B[i][kb](z), [0, 0.5, 1]))
                          for i in range(n)] for m in range(n)])

    ref = {
        "gamma1": mat(P, 0, P, 0), "gamma2": mat(S, 0, S, 0),
        "alpha1": mat(P, 0, P, 4), "alpha2": mat(S, 0, S, 4),
        "beta1": mat(P, 0, S, 3), "beta2": mat(S, 0, P, 3),
        "lambda1": mat(P, 0, P, 2), "lambda2": mat(S, 0, S, 2),
        "lambda3": mat(P, 0, S, 2), "lambda4": mat(S, 0, P, 2),
    }
    d_phi = np.array([float(P[m][1](0)) for m in range(n)])
    d_psi = np.array([float(S[m][1](0)) for m in range(n)])
    ref["delta1"] = 0.5 * np.outer(d_phi, d_phi)
    ref["delta2"] = 0.5 * np.outer(d_psi, d_phi)
    ref["delta3"] = 0.5 * np.outer(d_phi, d_psi)
    ref["delta4"] = 0.5 * np.outer(d_psi, d_psi)
    ref["xi1"] = np.ones((n, n))
    ref["dphi0"] = d_phi
    return ours, ref


@pytest.mark.parametrize("name", ["gamma1", "gamma2", "alpha1", "alpha2", "beta1", "beta2",
                                  "lambda1", "lambda2", "lambda3", "lambda4", "delta1", "delta2",
                                  "delta3", "delta4", "xi1", "dphi0"])
def test_appendix_a_coefficients_against_mpmath(brute, name):
    ours, ref = brute
    got, want = getattr(ours, name), ref[name]
    assert np.max(np.abs(got - want)) <= 1e-10 * np.max(np.abs(want))


def test_modes_are_orthogonal_and_stiffness_is_diagonal(brute):
    ours, _ = brute
    g = ours.gamma1
    assert np.max(np.abs(g - np.diag(np.diag(g)))) < 1e-12 * np.max(np.abs(g))
    assert np.allclose(ours.alpha1, np.diag(ours.Hx**4) @ g, rtol=1e-9, atol=1e-9 * np.abs(ours.alpha1).max())
