"""Parametric stability of the reduced models: adapter, zones, labels, cross-model checks."""

import numpy as np
import pytest
from scipy.optimize import brentq

from comparisons.paper import name_zones
from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.flutter import flutter_gamma
from reduced_models.response import simulate
from reduced_models.stability import chart, floquet, hill_system, zones


@pytest.mark.parametrize("make", [RigidLinear, lambda c: FlexibleLinear(c, 2)])
def test_hill_system_reproduces_model_state_matrix(lab, make):
    model = make(lab)
    nus, gammas = np.array([0.05, 0.8]), np.array([0.0003, 0.0015])
    hs = hill_system(model, nus, gammas)
    tau = np.array([0.3, 2.1])
    K = np.einsum("kt,kpij->ptij", hs.fK(tau), hs.K)
    C = np.einsum("kt,kpij->ptij", hs.fC(tau), hs.C)
    n = model.n_dof
    for p, (nu, g) in enumerate(zip(nus, gammas)):
        A = model.coefficients(nu, g).state_matrix(tau)
        assert np.allclose(A[:, n:, :n], -K[p], rtol=1e-12, atol=1e-14)
        assert np.allclose(A[:, n:, n:], -C[p], rtol=1e-12, atol=1e-14)


def test_floquet_growth_matches_simulation(lab):
    """Inside zone I the growth of a direct (DOP853) integration equals the Floquet rate."""
    case = lab.replace(alpha0=0.0, delta0=0.0)
    nu, g = 0.067, 0.0008
    rate = floquet(RigidLinear(case), nu, g).growth_per_revolution()[0]
    r = simulate(RigidLinear(case), nu, g, 40, np.array([1e-6, 1e-6, 0, 0]), method="dop853",
                 rtol=1e-10, atol=1e-20)
    env = np.array([np.max(np.abs(r.x[:2, (r.revolutions >= k) & (r.revolutions < k + 1)]))
                    for k in range(10, 40)])
    fit = np.polyfit(np.arange(10, 40) + 0.5, np.log(env), 1)[0]
    assert fit == pytest.approx(rate, rel=0.01)


@pytest.fixture(scope="module")
def lab_zones_rigid(request):
    from ujoint.cases import load_case

    return zones(RigidLinear(load_case("lab")), 0.0008, 0.015, 0.15, n_scan=1201)


def test_lab_zones_are_the_papers_four(lab_zones_rigid, lab):
    intervals = name_zones(lab, lab_zones_rigid.intervals)
    named = [iv["paper_name"] for iv in intervals if iv["paper_name"]]
    assert named == ["IV", "I", "III", "II"]
    kinds = {iv["paper_name"]: iv["kind"] for iv in intervals}
    assert kinds == {"IV": "difference", "I": "principal", "III": "sum", "II": "principal", None: "sum"}


def test_paper_names_only_for_a_case_that_declares_it(lab_zones_rigid, lab):
    """The analysis knows no Roman numerals; a copy of the laboratory shaft that keeps the
    name "laboratory" but does not declare ``reference`` gets none."""
    assert all(iv.paper_name is None for iv in lab_zones_rigid.intervals)
    assert not any(iv["label"].startswith(("I", "V")) for iv in lab_zones_rigid.intervals)
    copy = lab.replace(reference=None)
    assert copy.name == "laboratory"
    assert all(iv["paper_name"] is None for iv in name_zones(copy, lab_zones_rigid.intervals))


def test_zone_edges_are_roots(lab):
    model = RigidLinear(lab)
    z = zones(model, 0.0008, 0.06, 0.075, n_scan=301)
    (iv,) = z.intervals
    rho = floquet(model, np.array([iv["nu_lo"] - 2e-6, iv["nu_lo"] + 2e-6, iv["nu_hi"] - 2e-6,
                                   iv["nu_hi"] + 2e-6]), 0.0008).spectral_radius
    assert rho[0] < 1 < rho[1] and rho[2] > 1 > rho[3]


def test_flexible_tends_to_rigid_for_a_stiff_shaft(lab):
    """kappa = K l^3 / EI -> 0: the flexible model's spectral radius over zones IV-II
    approaches the rigid one. Stiffening E by s leaves the rigid problem unchanged when
    Gamma is divided by s and nu by sqrt(s); the flexible one then loses its bending."""
    def gap(s):
        case = lab.replace(youngs_modulus=s * lab.youngs_modulus)
        nus = np.linspace(0.02, 0.125, 40) / np.sqrt(s)
        rr = floquet(RigidLinear(case), nus, 0.0008 / s, n_check=0).spectral_radius
        rf = floquet(FlexibleLinear(case, 2), nus, 0.0008 / s, n_check=0).spectral_radius
        return np.max(np.abs(rf - rr)), rr

    g1, rr1 = gap(1.0)
    g25, rr25 = gap(25.0)
    assert np.allclose(rr1, rr25, rtol=1e-9)  # the rigid problem is indeed unchanged
    # edges move by O(kappa); near an edge rho - 1 ~ sqrt(nu - edge), so the largest gap
    # shrinks at least like sqrt(kappa): a factor 5 for s = 25 (measured: 9)
    assert g25 < 0.2 * g1


def test_rigid_and_flexible_principal_zones_agree(lab):
    """Figs 5-6: zones I and II agree to 2 % in nu (III, IV differ more: README). Eq 31 as
    printed: with the consistent span torque the bending pair flutters at this torque and
    the whole range is unstable (docs/torque.md)."""
    for lo, hi, name in ((0.06, 0.075, "I"), (0.113, 0.126, "II")):
        er = [iv for iv in name_zones(lab, zones(RigidLinear(lab), 0.0008, lo, hi,
                                                 n_scan=201).intervals)
              if iv["paper_name"] == name]
        ef = [iv for iv in name_zones(lab, zones(FlexibleLinear(lab.with_idealization(torque_form="paper", load="follower"), 2),
                                                 0.0008, lo, hi, n_scan=201).intervals)
              if iv["paper_name"] == name]
        assert len(er) == len(ef) == 1
        assert ef[0]["nu_lo"] == pytest.approx(er[0]["nu_lo"], rel=0.02)
        assert ef[0]["nu_hi"] == pytest.approx(er[0]["nu_hi"], rel=0.02)


def test_monodromy_flutter_boundary_matches_section5(automotive):
    """Away from parametric zones the monodromy boundary is the eq 35 boundary."""
    model = RigidLinear(automotive)
    nu = 1.0
    gf = flutter_gamma(model, nu)
    f = lambda g: floquet(model, nu, g, n_check=0).spectral_radius[0] - 1.0
    gm = brentq(f, 0.5 * gf, 2.0 * gf, xtol=1e-12)
    assert gm == pytest.approx(gf, rel=0.01)


def test_chart_small_grid(lab):
    ch = chart(RigidLinear(lab), np.linspace(0.05, 0.08, 12), np.linspace(0, 0.001, 5))
    assert ch.spectral_radius.shape == (5, 12)
    assert not ch.unstable[0].any()  # no torque, damped: stable
    assert ch.unstable[-1].any()  # zone I at Gamma = 0.001
    assert ch.liouville_max < 1e-8
    assert any(lbl == "nu1/1" for lbl, _, _ in ch.labels)
    from comparisons.paper import name_chart
    assert any(lbl.startswith("I: nu1/1") for lbl, _, _ in name_chart(lab, ch).labels)


def test_a_loose_point_does_not_hide_the_others(automotive):
    # measured: the decoupled engine's own bound at a heavily damped low-speed point is 5.7
    # on a radius of 0.105; beside it in one batch, a point of zone I grows (rho 1.2). The
    # batch's estimate as every point's tolerance would call that point stable; each point's
    # own tolerance does not. The fixed-step reference engine decides both.
    from reduced_models.stability import point_tolerance, unstable_tolerance

    model = RigidLinear(automotive.replace(cx=9.275, cy=9.275))
    nu, gamma = np.array([0.005123999490521623, 0.0370]), np.array([0.000125, 0.00075])
    r = floquet(model, nu, gamma)
    ref = floquet(model, nu, gamma, method="dop853")
    assert ref.spectral_radius[1] > 1.1 and ref.spectral_radius[0] < 0.2
    assert r.spectral_radius[1] < 1 + unstable_tolerance(r.error_estimate)  # hidden by the batch's
    tol = point_tolerance(r)
    assert r.spectral_radius[1] > 1 + tol[1] and r.spectral_radius[0] < 1 + tol[0]
    ch = chart(model, [0.005123999490521623, 0.0370], [0.000125, 0.00075])
    assert ch.unstable[1, 1] and not ch.unstable[0, 0]
