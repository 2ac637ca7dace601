"""Flutter (section 5): closed form, zero damping, the practical box of Figs 3-4."""

import math

import numpy as np
import pytest

from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.flutter import flutter_boundary, flutter_eigenvalues, flutter_gamma, growth_margin


def section5_root(K, C, eta, nu, gamma):
    """The root printed in section 5 for K~x = K~y, C~x = C~y."""
    return (-C + eta * nu * 1j + np.sqrt((C**2 - nu**2 * eta**2 - 4 * K) + (4 * gamma - 2 * C * nu * eta) * 1j)) / (2 * nu)


@pytest.mark.parametrize("nu,gamma", [(0.05, 1e-4), (0.5, 1e-3), (2.0, 3e-3)])
@pytest.mark.parametrize("damping", [0.0, 1.0])
def test_closed_form_root_equal_stiffness(lab, nu, gamma, damping):
    c = lab.replace(kx=lab.ky, cx=damping * lab.cy, cy=damping * lab.cy)
    lam = flutter_eigenvalues(RigidLinear(c), nu, gamma)
    ref = section5_root(c.Ky_t, c.Cy_t, c.eta, nu, gamma)
    assert np.min(np.abs(lam - ref)) < 1e-12 * abs(ref)
    if damping == 0.0:
        assert ref.real > 0


@pytest.mark.parametrize("model_cls", [RigidLinear, lambda c: FlexibleLinear(c, 3),
                                       lambda c: FlexibleLinear(c.with_idealization(torque_form="paper", load="follower"), 3)])
@pytest.mark.parametrize("case_name", ["lab", "automotive"])
def test_zero_damping_is_unstable_everywhere(model_cls, case_name, request):
    case = request.getfixturevalue(case_name).replace(cx=0.0, cy=0.0)
    model = model_cls(case)
    for nu in (0.01, 0.1, 0.7, 2.0):
        for gamma in (1e-6, 1e-4, 1e-3, 5e-3):
            lam = flutter_eigenvalues(model, nu, gamma)
            # far above the round-off allowance, not a numerical artefact
            assert growth_margin(model, nu, gamma) > 0
            assert np.max(lam.real) > 1e3 * 1e-15 * np.max(np.abs(lam))


def test_conservative_at_zero_torque_is_not_flagged(lab):
    model = RigidLinear(lab.replace(cx=0.0, cy=0.0))
    assert growth_margin(model, 0.5, 0.0) < 0


@pytest.mark.parametrize("model_cls", [RigidLinear,
                                       lambda c: FlexibleLinear(c.with_idealization(torque_form="paper", load="follower"), 3)])
def test_lab_boundary_outside_practical_box(lab, model_cls):
    """Figs 3-4: the light damping puts flutter outside nu <= 2, Gamma <= 0.0021 -- for the
    rigid model and for eq 31 as printed (docs/torque.md)."""
    res = flutter_boundary(model_cls(lab), np.linspace(0.02, 2.0, 12))
    assert res.outside_box()
    assert np.all(res.gamma_f > lab.gamma_max)


def test_consistent_flexible_flutters_inside_practical_box(lab):
    """With the span torque's consistent sign (docs/torque.md) the bending pairs flutter
    under the follower torque far inside the box: the paper's Fig 4 conclusion does not hold.
    Fails if the sign is flipped back (then Gamma_f > 0.0021 as above)."""
    res = flutter_boundary(FlexibleLinear(lab, 3), np.linspace(0.02, 2.0, 12))
    assert not res.outside_box()
    assert np.all(res.gamma_f < 0.1 * lab.gamma_max)


def test_boundary_is_a_crossing(lab):
    model = RigidLinear(lab)
    g = flutter_gamma(model, 0.8)
    assert growth_margin(model, 0.8, g * (1 - 1e-6)) < 0 < growth_margin(model, 0.8, g * (1 + 1e-6))


def test_more_damping_raises_boundary(lab):
    model_lo = RigidLinear(lab)
    model_hi = RigidLinear(lab.replace(cx=10 * lab.cx, cy=10 * lab.cy))
    assert flutter_gamma(model_hi, 0.5) > flutter_gamma(model_lo, 0.5)


# ---- pair by pair, and the limit as the pairs grow ------------------------------------------
def test_undamped_follower_onset_converges_to_the_closed_form(lab):
    """Without material damping every pair's threshold is converged on its own, the pairs
    fall towards the closed-form limit sqrt(cx cy) sqrt(EI / rho A) / (J Omega0^2)
    (reduced_models.flutter.follower_flutter_limit, derived there from pinned-free modes),
    and the onset with N terms, set by the highest pair kept, converges to it: within 2 %
    from N = 8 at nu = 0.08 (measured 1.669e-5 against 1.645e-5). The Galerkin pairs at low
    speed approach it from above; their Aitken extrapolation lands within 0.5 %."""
    from reduced_models.flutter import follower_flutter_limit, pair_flutter_gamma

    lim = follower_flutter_limit(lab)
    EI, rA = lab.bending_stiffness, lab.mass_per_length
    assert lim == pytest.approx(math.sqrt(lab.cx * lab.cy) * math.sqrt(EI / rA)
                                / (lab.J * lab.omega0**2), rel=1e-12)
    g8 = pair_flutter_gamma(FlexibleLinear(lab, 8), 0.08, gamma_max=0.01)
    assert int(np.argmin(g8)) == 7 and g8.min() == pytest.approx(lim, rel=0.02)
    g12 = pair_flutter_gamma(FlexibleLinear(lab, 12), 0.003, gamma_max=0.01)
    assert np.all(np.diff(g12[1:]) < 0) and np.all(g12[1:] > lim)
    a, b, c = g12[-3:]
    aitken = c - (c - b) ** 2 / ((c - b) - (b - a))
    assert aitken == pytest.approx(lim, rel=5e-3)
    # the thresholds of the pairs both keep are the same with 8 and 12 terms (1 %)
    g12_fast = pair_flutter_gamma(FlexibleLinear(lab, 12), 0.08, gamma_max=0.01)
    assert np.allclose(g12_fast[:8], g8, rtol=0.01)


def test_no_limit_with_material_damping_or_a_conservative_load(lab):
    from reduced_models.flutter import follower_flutter_limit, pair_flutter_gamma

    assert follower_flutter_limit(lab.replace(material_damping_ratio=0.005)) == math.inf
    assert follower_flutter_limit(lab.replace(load="semitangential")) == math.inf
    assert follower_flutter_limit(lab.replace(load="axial")) == follower_flutter_limit(lab)
    g = pair_flutter_gamma(FlexibleLinear(lab.replace(material_damping_ratio=0.005), 5), 0.08,
                           gamma_max=1.0)
    assert np.all(np.diff(g[1:]) > 0)  # the higher the pair, the later it flutters


def test_material_damping_threshold_near_the_critical_speed(lab):
    """Pair 1 with 0.5 % material damping towards the first bending critical speed: the
    threshold falls linearly in nu (rotating damping acts on the forward whirl in proportion
    to 1 - Omega / omega_n, Jeffcott), from 0.0006 near nu = 1.1 (0.7 of the critical speed)
    to about 5e-5 just below it. References: the FE shaft (its own discretization) at the
    same points within 2 %, and the straight line through the curve at 0.3..0.9 of the
    critical speed, which must predict the value at 0.999 within 5 %."""
    from reduced_models.fe import FiniteElementShaft
    from reduced_models.flutter import pair_flutter_gamma
    from reduced_models.frequencies import natural_frequencies

    c = lab.replace(material_damping_ratio=0.005)
    gal = FlexibleLinear(c, 4)
    fe = FiniteElementShaft(c, elements=16, modes=8)
    crit = float(natural_frequencies(gal).nu_n[2])
    fr = np.array([0.3, 0.5, 0.7, 0.9, 0.999])
    g = np.array([pair_flutter_gamma(gal, f * crit, gamma_max=1.0)[1] for f in fr])
    gfe = np.array([pair_flutter_gamma(fe, f * crit, gamma_max=1.0)[1] for f in (0.7, 0.999)])
    assert gfe == pytest.approx(g[[2, 4]], rel=0.02)
    assert g[2] == pytest.approx(6.0e-4, rel=0.03) and g[4] < 6e-5
    line = np.polyfit(fr[:4], g[:4], 1)
    assert np.polyval(line, fr[4]) == pytest.approx(g[4], rel=0.05)
