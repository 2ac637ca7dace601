"""The Floquet engines against each other: the decoupled monodromy engine, Hill's
method and the fixed-step DOP853 reference."""

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import mathieu_a, mathieu_b

from reduced_models import FlexibleLinear, RigidLinear, make_model
from reduced_models import decoupled as dc
from reduced_models.floquet import HillSystem, monodromy
from reduced_models.hill import hill_floquet
from reduced_models.stability import floquet, hill_system, zones
from ujoint.errors import InputError

NUS = np.array([0.02, 0.067, 0.1, 0.5, 1.5])
GAMMAS = np.array([0.0008, 0.0008, 0.0012, 0.001, 0.0003])


def _ones(t):
    return np.ones((1,) + np.shape(t))


def mathieu(a, q):
    a = np.atleast_1d(np.asarray(a, float))
    K = np.stack([a, np.full_like(a, -2 * q)])[:, :, None, None]
    return HillSystem(K, lambda t: np.stack([np.ones_like(t), np.cos(2 * t)]),
                      np.zeros((1, len(a), 1, 1)), _ones, np.pi)


@pytest.mark.parametrize("case_name", ["lab", "automotive"])
@pytest.mark.parametrize("terms", [2, 3, 6, 8])
def test_decoupled_matches_reference(case_name, terms, request):
    case = request.getfixturevalue(case_name if case_name == "lab" else "automotive")
    hs = hill_system(FlexibleLinear(case, terms), NUS, GAMMAS)
    # the reference at its own default fails its Liouville check at N >= 4
    ref = monodromy(hs, h_omega=0.25, liouville_tol=None)
    new = dc.monodromy_decoupled(hs)
    assert np.max(np.abs(new.spectral_radius - ref.spectral_radius)) < 1e-8
    assert new.error_estimate < 1e-8 and new.liouville_error.max() < 1e-8
    assert np.max(new.steps) <= 64  # steps follow the slow blocks, not the top mode


def test_decoupled_flutter_and_low_speed(lab):
    """Strongly unstable points (bending-pair flutter, consistent torque) and nu = 0.003,
    where the fixed-step engine needs 26 000 steps (N = 3) per period."""
    hs = hill_system(FlexibleLinear(lab, 3), [0.003, 0.01, 0.02], [0.0008, 0.0008, 0.0004])
    ref = monodromy(hs, h_omega=0.25, max_steps=10**6, liouville_tol=None)
    new = dc.monodromy_decoupled(hs)
    assert np.all(ref.spectral_radius > 1.05)
    assert np.allclose(new.spectral_radius, ref.spectral_radius, rtol=1e-9, atol=1e-8)
    assert new.liouville_error.max() < 1e-9  # the reference needs h_omega 0.25 here


def test_default_settings_pass_liouville_n8_low_speed(lab, automotive):
    """The defaults never fail their Liouville check for N <= 8, nu >= 0.003."""
    r = floquet(FlexibleLinear(lab, 8), [0.003, 0.003, 2.0], [0.0008, 0.0, 0.0012])
    assert r.liouville_error.max() < 1e-8
    assert r.error_estimate < 1e-8
    # the corners of the cases' boxes, deep in torque flutter at the lowest speed included:
    # floquet raises a SolverError when its Liouville check fails (this one did, at 3e-6,
    # before the check allowed the determinant's round-off there)
    for case in (lab, automotive):
        r = floquet(FlexibleLinear(case, 8), [0.003, 0.003, 2.0, 2.0],
                    [case.gamma_max, 0.0, case.gamma_max, 0.0])
        assert np.all(np.isfinite(r.spectral_radius))


def test_decoupled_fe_model(lab):
    m = make_model("fe", lab, elements=16, modes=8)
    hs = hill_system(m, [0.05, 0.3], [0.0008, 0.001])
    ref = monodromy(hs, h_omega=0.2)
    assert np.allclose(dc.monodromy_decoupled(hs).spectral_radius, ref.spectral_radius,
                       rtol=0, atol=1e-8)


def test_decoupled_monodromy_matrix_and_multipliers(lab):
    hs = hill_system(FlexibleLinear(lab, 2), [0.067, 0.5], [0.0008, 0.001])
    ref = monodromy(hs, keep_matrices=True)
    new = dc.monodromy_decoupled(hs, keep_matrices=True)
    # the matrix carries the neglected inter-cluster coupling at first order, the
    # multipliers only at second order
    assert np.allclose(new.monodromy, ref.monodromy, atol=1e-6)
    assert _same_set(new.multipliers, ref.multipliers, 1e-7)


def _same_set(a, b, tol):
    return all(np.min(np.abs(b[p][None, :] - a[p][:, None]), axis=1).max() < tol
               for p in range(len(a)))


@pytest.mark.parametrize("terms, nus, gammas", [
    (2, [0.05, 0.8], [0.0, 0.001]),
    # N = 6 under torque: several decoupling passes, conjugate cluster pairs, one big cluster
    (6, [0.015, 0.067, 0.15, 1.5], [0.0012, 0.0008, 0.0006, 0.001])])
def test_decoupled_kernel_matches_numpy(lab, monkeypatch, terms, nus, gammas):
    hs = hill_system(FlexibleLinear(lab, terms), nus, gammas)
    a = dc.monodromy_decoupled(hs)
    monkeypatch.setenv("UJOINT_FLOQUET", "numpy")
    b = dc.monodromy_decoupled(hs)
    # round-off only (the two solve I + P differently): relative to the spectral radius
    assert _same_set(a.multipliers, b.multipliers, 1e-11 * max(1.0, a.spectral_radius.max()))
    assert np.array_equal(a.steps, b.steps)


@pytest.mark.parametrize("k, r", [(3, 0), (2, 3), (0, 2)])
def test_real_modal_basis_round_trip(k, r):
    """The decoupling's real basis and the complex modal one differ by a constant unitary:
    real matrices map to conjugate-symmetric ones and back exactly."""
    b = dc._Basis(k, r)
    X = np.random.default_rng(1).normal(size=(3, b.m2, b.m2))
    Xc = b.to_complex(X)
    p = b.partner
    assert np.allclose(Xc[:, p][:, :, p], Xc.conj(), atol=1e-15)
    assert np.allclose(b.to_real(Xc), X, atol=1e-14)
    # the norm is kept (U is unitary)
    assert np.allclose(np.linalg.norm(Xc, axis=(1, 2)), np.linalg.norm(X, axis=(1, 2)))


def test_decoupled_overdamped_modes():
    """Real eigenvalues of the mean (an overdamped mode) next to a lightly damped pair, and
    a batch mixing points with and without them: against the fixed-step reference."""
    n, P = 2, 4
    K0 = np.zeros((P, n, n))
    K0[:, 0, 0] = [1.0, 1.0, 1.0, 1.0]
    K0[:, 1, 1] = [0.3, 2.5, 0.3, 1.5]
    C0 = np.zeros((P, n, n))
    C0[:, 0, 0] = 0.02
    C0[:, 1, 1] = [3.0, 3.0, 0.1, 3.0]  # c^2 > 4k: overdamped at points 0, 1 and 3
    Kp = np.zeros((P, n, n))
    Kp[:, 0, 0] = -0.4
    Kp[:, 0, 1] = Kp[:, 1, 0] = 0.3
    Kp[:, 1, 1] = 0.2
    hs = HillSystem(np.stack([K0, Kp]), lambda t: np.stack([np.ones_like(t), np.cos(2 * t)]),
                    C0[None], _ones, np.pi)
    lam = np.linalg.eigvals(np.block([[np.zeros((P, n, n)), np.broadcast_to(np.eye(n), (P, n, n))],
                                      [-K0, -C0]]))
    assert np.sum(lam.imag == 0, axis=1).tolist() == [2, 0, 0, 2]
    ref = monodromy(hs, h_omega=0.1, liouville_tol=None)
    new = dc.monodromy_decoupled(hs)
    assert np.max(np.abs(new.spectral_radius - ref.spectral_radius)) < 1e-9
    assert _same_set(new.multipliers, ref.multipliers, 1e-8)
    assert new.liouville_error.max() < 1e-10


def test_liouville_check_and_its_round_off_floor(lab):
    """Far inside torque flutter (rho 2.7e5 per half turn, nu = 0.003) a block's
    determinant carries round-off eps * cond ~ 1e-5 whatever the integration did: the
    check then allows that floor; elsewhere it fails at 1e-8, as before."""
    from reduced_models.floquet import sorted_checked
    from ujoint.errors import SolverError

    hs = hill_system(FlexibleLinear(lab, 2), [0.003, 0.1], [0.0021, 0.001])
    r = dc.monodromy_decoupled(hs)
    ref = monodromy(hs, h_omega=0.1, max_steps=10**7, liouville_tol=None)
    assert r.spectral_radius[0] > 1e5
    assert np.allclose(r.spectral_radius, ref.spectral_radius, rtol=1e-10)
    assert r.liouville_error[1] < 1e-10
    exact = hs.trace_integral()
    m = np.ones((2, 8), complex)
    with pytest.raises(SolverError, match="Liouville check failed at point 1"):
        sorted_checked(m, exact + np.array([0.0, 1e-7]), hs, 1e-8, "test")
    with pytest.raises(SolverError, match="Liouville check failed at point 1"):
        sorted_checked(m, exact + np.array([0.0, 1e-7]), hs, 1e-8, "test", np.array([1e-4, 1e-15]))
    sorted_checked(m, exact + np.array([1e-4, 0.0]), hs, 1e-8, "test", np.array([1e-4, 1e-15]))


def test_cost_estimate_is_the_steps_used(lab):
    """The up-front estimate (no integration) is what the integration then uses."""
    hs = hill_system(FlexibleLinear(lab, 6), [0.003, 0.02, 0.1, 1.5], [0.0008, 0.0, 0.0012, 0.001])
    assert np.array_equal(dc.estimate_cost(hs), dc.monodromy_decoupled(hs).steps)


def test_cost_is_named_up_front(lab):
    hs = hill_system(FlexibleLinear(lab, 3), [0.5, 0.003], [0.0, 0.0008])
    with pytest.raises(InputError, match="steps per period"):
        dc.monodromy_decoupled(hs, max_steps=100)


@pytest.mark.parametrize("q", [0.5, 2.0, 6.0])
@pytest.mark.parametrize("m", [0, 1, 2, 3])
def test_hill_mathieu_transition_curves(q, m):
    """Hill's method puts the stability boundaries on a_m(q), b_m(q)."""
    refs = [mathieu_a(m, q)] + ([mathieu_b(m, q)] if m > 0 else [])
    every = [mathieu_a(k, q) for k in range(6)] + [mathieu_b(k, q) for k in range(1, 6)]
    for ref in refs:
        gap = min(abs(ref - x) for x in every if abs(ref - x) > 1e-12)
        f = lambda a: hill_floquet(mathieu(a, q), harmonics=20, liouville_tol=None).spectral_radius[0] - 1.0 - 1e-9
        d = 0.3 * gap
        lo, hi = ref - d, ref + d
        assert (f(lo) > 0) != (f(hi) > 0)
        assert abs(brentq(f, lo, hi, xtol=1e-12) - ref) < 1e-6


def test_hill_mathieu_exponents_match_monodromy():
    a = np.linspace(-1, 12, 40)
    h = hill_floquet(mathieu(a, 1.5))
    r = monodromy(mathieu(a, 1.5))
    assert np.allclose(h.spectral_radius, r.spectral_radius, atol=1e-10)
    assert np.all(h.steps >= 6)  # harmonics used are reported


@pytest.mark.parametrize("case_name", ["lab", "automotive"])
@pytest.mark.parametrize("make", [RigidLinear, lambda c: FlexibleLinear(c, 2),
                                  lambda c: FlexibleLinear(c, 3)])
def test_hill_matches_monodromy_engines(case_name, make, request):
    case = request.getfixturevalue(case_name)
    hs = hill_system(make(case), NUS[:4], GAMMAS[:4])
    h = hill_floquet(hs)
    assert np.allclose(h.spectral_radius, dc.monodromy_decoupled(hs).spectral_radius, atol=1e-9)
    assert h.liouville_error.max() < 1e-8


def test_zone_edges_hill_vs_monodromy(lab, automotive):
    """The two methods agree on zone edges to 1e-5 in nu. The automotive shaft
    with the consistent torque flutters at every speed of its box (no edges there), so its
    parametric zones V and VI are taken with the paper's torque form; every edge must lie
    inside the scanned range (an interval clipped by the range would compare nothing)."""
    for model, g, lo, hi, count in (
            (RigidLinear(lab), 0.0008, 0.06, 0.075, 1),
            (FlexibleLinear(automotive.with_idealization(torque_form="paper", load="follower"), 2), 0.0004, 0.79, 0.825, 2)):
        zm = zones(model, g, lo, hi, n_scan=41, method="monodromy")
        zh = zones(model, g, lo, hi, n_scan=41, method="hill")
        assert len(zm.intervals) == len(zh.intervals) == count
        for a, b in zip(zm.intervals, zh.intervals):
            assert lo < a["nu_lo"] < a["nu_hi"] < hi
            assert abs(a["nu_lo"] - b["nu_lo"]) < 1e-5 and abs(a["nu_hi"] - b["nu_hi"]) < 1e-5


def test_unknown_method(lab):
    with pytest.raises(InputError, match="unknown Floquet method"):
        floquet(RigidLinear(lab), 0.1, 0.0, method="magic")


def test_the_dop853_tableau_satisfies_the_order_conditions():
    """SciPy's private table, read in one place: a moved or changed table fails here (and
    at import) rather than giving wrong multipliers."""
    from reduced_models._tableau import N_STAGES, order_defects

    assert N_STAGES == 12
    assert max(order_defects().values()) < 1e-13
    from reduced_models._tableau import A, B, C

    assert max(order_defects(A, B * (1 + 1e-6), C).values()) > 1e-7  # the check can fail
