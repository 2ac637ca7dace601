"""Multipliers about the periodic steady motion (reduced_models/orbit.py) and the exact
Hooke-joint model (reduced_models/hooke_exact.py), against independent references: eq 21
(RigidLinear's Floquet) for a straight joint, where the steady motion is the axis, and the
Exudyn model (its own Floquet, multibody/floquet.py) for the case's angled joint."""

import math

import numpy as np
import pytest

from comparisons.points import growth_gamma, growth_points, straight
from multibody import make_model
from multibody.floquet import period_map
from reduced_models.hooke_exact import RigidExactHooke
from reduced_models.orbit import orbit_multipliers
from reduced_models.rigid import RigidLinear, RigidNonlinear
from reduced_models.stability import floquet
from ujoint.errors import InputError


def _top(r):
    return float(np.max(r.growth_per_revolution))


def test_exact_hooke_kinematics_inverse(lab):
    """The bearing-end state and the joint state are inverse maps (any time, any state)."""
    m = RigidExactHooke(lab)
    x = np.array([0.03, -0.02, 0.01, 0.004])
    for tau in (0.0, 1.3, math.pi):
        z = m.lateral(x, tau, 0.07)
        assert np.allclose(m.state(z, tau, 0.07, guess=x[:2] * 0.5), x, atol=1e-10)


def test_exact_hooke_speed_ratio_is_hookes(lab):
    """Undeflected joint: the driven spin is Hooke's ratio cos(theta) / (1 - sin^2(theta)
    sin^2(phi - phi0)), whose extremes are cos(theta) and 1 / cos(theta)."""
    m = RigidExactHooke(lab)
    theta = math.acos(m.K[2])
    ratios = [m.nominal_ratio(phi) for phi in np.linspace(0.0, math.pi, 721)]
    assert min(ratios) == pytest.approx(math.cos(theta), rel=1e-6)
    assert max(ratios) == pytest.approx(1.0 / math.cos(theta), rel=1e-6)


@pytest.mark.parametrize("model_cls", [RigidExactHooke,
                                       lambda c: RigidNonlinear(c, bearing="fixed")])
def test_straight_joint_reduces_to_eq21(lab, model_cls):
    """Straight joint: the steady motion is the axis and both non-linear models linearize
    to eq 21 (zone I, the laboratory's growth torque)."""
    sc, g = straight(lab), growth_gamma(lab)
    nu = growth_points(lab, g)["zone I (principal nu1)"]
    r = orbit_multipliers(model_cls(sc), nu, g)
    ref = float(floquet(RigidLinear(sc), nu, g).growth_per_revolution()[0])
    assert _top(r) == pytest.approx(ref, abs=2e-5)
    assert r.settings["orbit_deg"] < 1e-6


def test_angled_joint_exact_model_agrees_with_exudyn(lab):
    """The laboratory's 10/10 deg joint at its growth torque: the torque deflects the
    shaft by 2 deg, zone I grows at 0.298 per revolution, not eq 21's 0.2825. The exact
    Hooke model and exudyn-rigid agree to 1e-4 (measured 1e-5); eqs 19-20, which take the
    spin and the joint moment from the undeflected joint, miss half of the change."""
    g = growth_gamma(lab)
    nu = growth_points(lab, g)["zone I (principal nu1)"]
    exact = orbit_multipliers(RigidExactHooke(lab), nu, g, rtol=1e-9)
    mb = period_map(make_model("exudyn-rigid", lab), nu, g, step_check=False)
    eq21 = float(floquet(RigidLinear(lab), nu, g).growth_per_revolution()[0])
    assert _top(exact) == pytest.approx(_top(mb), abs=1e-4)
    assert _top(exact) - eq21 > 0.01  # the effect is real and far above the tolerances
    assert exact.settings["orbit_deg"] > 1.0


def test_bad_input(lab):
    with pytest.raises(InputError, match="gamma"):
        orbit_multipliers(RigidExactHooke(lab), 0.07, -1.0)
    with pytest.raises(InputError, match="cross_inertia"):
        RigidExactHooke(lab, cross_inertia=-1.0)
