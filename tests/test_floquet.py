"""Floquet engine against published functions and closed forms."""

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import mathieu_a, mathieu_b

from reduced_models.floquet import HillSystem, monodromy


def _ones(t):
    return np.ones((1,) + np.shape(t))


def mathieu(a, q, c=0.0):
    """y'' + c y' + (a - 2 q cos 2t) y = 0, period pi, batched over a."""
    a = np.atleast_1d(np.asarray(a, float))
    K = np.stack([a, np.full_like(a, -2 * q)])[:, :, None, None]
    C = np.full((1, len(a), 1, 1), float(c))
    return HillSystem(K, lambda t: np.stack([np.ones_like(t), np.cos(2 * t)]), C, _ones, np.pi)


def trace(sys):
    S = monodromy(sys, keep_matrices=True).monodromy
    return np.trace(S, axis1=1, axis2=2)


@pytest.mark.parametrize("q", [0.5, 2.0, 6.0])
@pytest.mark.parametrize("m", [0, 1, 2, 3])
def test_mathieu_transition_curves(q, m):
    """On a_m(q), b_m(q) the multiplier is +1 (m even, period pi) or -1 (m odd)."""
    sign = 1 if m % 2 == 0 else -1
    refs = [mathieu_a(m, q)] + ([mathieu_b(m, q)] if m > 0 else [])
    gap = abs(mathieu_a(m, q) - mathieu_b(m, q)) if m > 0 else 1.0
    for ref in refs:
        f = lambda a: trace(mathieu(a, q))[0] - 2 * sign
        d = 0.3 * gap
        root = brentq(f, ref - d, ref + d, xtol=1e-13)
        assert abs(root - ref) < 1e-6


def test_mathieu_batched_matches_pointwise():
    a = np.linspace(-1, 12, 200)
    batch = monodromy(mathieu(a, 1.5)).spectral_radius
    single = np.array([monodromy(mathieu(x, 1.5)).spectral_radius[0] for x in a[::40]])
    assert np.allclose(batch[::40], single, rtol=1e-13)


@pytest.mark.parametrize("c", [0.05, 0.3])
def test_damped_mathieu_reduction(c):
    """y = exp(-c t / 2) w turns the damped equation into the undamped one with
    a - c^2 / 4, so its multipliers are exp(-c pi / 2) times the undamped ones
    (period pi): |sigma| ratio exp(-c pi / 2), same phase."""
    a = np.linspace(-0.5, 10, 60)
    q = 1.2
    damped = monodromy(mathieu(a, q, c)).multipliers
    undamped = monodromy(mathieu(a - c**2 / 4, q)).multipliers
    ref = np.sort_complex(undamped * np.exp(-c * np.pi / 2))
    assert np.allclose(np.sort_complex(damped), ref, atol=1e-9)


def test_meissner_closed_form():
    """y'' + (a + b sgn cos 2t) y = 0: piecewise constant over quarter periods; the trace
    of the monodromy matrix over pi is known in closed form."""
    a, b = 3.0, 1.7
    w1, w2 = np.sqrt(a + b), np.sqrt(a - b)
    T = np.pi
    # intervals: [0, T/4) +, [T/4, 3T/4) -, [3T/4, T) +  -> equivalent to +T/2, -T/2 by cyclicity
    def M(w, t):
        return np.array([[np.cos(w * t), np.sin(w * t) / w], [-w * np.sin(w * t), np.cos(w * t)]])
    ref = np.trace(M(w1, T / 2) @ M(w2, T / 2))
    def square(t):
        # one value per step (row): the switches at T/4, 3T/4 fall on step boundaries
        t = np.asarray(t)
        mid = np.mean(t, axis=-1, keepdims=True) if t.ndim == 2 else t
        return np.stack([np.ones_like(t), np.broadcast_to(np.sign(np.cos(2 * mid)), t.shape)])

    sysm = HillSystem(np.array([[[[a]]], [[[b]]]]), square, np.zeros((1, 1, 1, 1)), _ones, T)
    got = trace(sysm)[0]
    assert got == pytest.approx(ref, abs=1e-9)


def test_liouville_holds_with_damping():
    a = np.linspace(0.5, 8, 40)
    r = monodromy(mathieu(a, 2.0, 0.2))
    assert np.max(r.liouville_error) < 1e-8
    assert np.allclose(np.abs(np.prod(r.multipliers, axis=1)), np.exp(-0.2 * np.pi), rtol=1e-8)


def hsu_system(eps, nu_grid, w1=1.0, w2=1.6, b11=1.0, b12=0.7, b21=0.4, b22=1.0):
    """q'' + (W^2 + 2 eps B cos(nu t)) q = 0 written with period pi: t = 2 s / nu."""
    nu = np.atleast_1d(nu_grid)
    P = len(nu)
    W2 = np.diag([w1**2, w2**2])
    B = np.array([[b11, b12], [b21, b22]])
    scale = (2.0 / nu) ** 2  # d^2/dt^2 = (nu/2)^2 d^2/ds^2
    K0 = scale[:, None, None] * W2[None]
    K1 = scale[:, None, None] * (2 * eps * B)[None]
    return HillSystem(np.stack([K0, K1]), lambda s: np.stack([np.ones_like(s), np.cos(2 * s)]),
                      np.zeros((1, P, 2, 2)), _ones, np.pi)


def _edges(eps, centre, halfwidth_guess, **kw):
    nus = np.linspace(centre - 3 * halfwidth_guess, centre + 3 * halfwidth_guess, 801)
    rho = monodromy(hsu_system(eps, nus, **kw)).spectral_radius
    uns = nus[rho > 1 + 1e-9]
    return uns.min(), uns.max()


def test_hsu_principal_zone_width():
    """Hsu (1963): principal zone of mode i at nu = 2 w_i with half-width eps |b_ii| / w_i."""
    eps = 1e-3
    lo, hi = _edges(eps, 2.0, eps)
    assert (hi - lo) / 2 == pytest.approx(eps * 1.0 / 1.0, rel=0.02)


def test_hsu_sum_combination_zone_width():
    """Sum-type combination zone at nu = w1 + w2 with half-width
    eps sqrt(b12 b21 / (w1 w2)) (b12 b21 > 0)."""
    eps, w1, w2 = 1e-3, 1.0, 1.6
    lo, hi = _edges(eps, w1 + w2, eps, w1=w1, w2=w2)
    assert (hi - lo) / 2 == pytest.approx(eps * np.sqrt(0.7 * 0.4 / (w1 * w2)), rel=0.03)


def test_compiled_kernel_matches_numpy_form(lab):
    """The numba kernel and the numpy reference do the same arithmetic."""
    from reduced_models import FlexibleLinear
    from reduced_models import floquet as fq
    from reduced_models.stability import hill_system

    if fq._kernel() is None:
        pytest.skip("numba not installed")
    hs = hill_system(FlexibleLinear(lab, 2), np.array([0.05, 0.8, 1.5]), np.array([0.0, 0.001, 0.002]))
    assert np.allclose(fq._monodromy_fixed(hs, 64), fq._monodromy_numpy(hs, 64), rtol=0, atol=1e-12)
