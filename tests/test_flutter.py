"""Flutter (section 5): closed form, zero damping, the practical box of Figs 3-4."""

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
