"""The exact Hooke-joint rigid model (``rigid-exact``, reduced_models/hooke_exact.py) and the
multipliers about a periodic steady motion (reduced_models/orbit.py), under every load and
bearing law of the idealization.

References from outside the code under test: Hooke's speed ratio (closed form), scipy's
adaptive DOP853 for the compiled fixed-step flow, eq 21 (RigidLinear's Floquet) for a straight
joint, where every law linearizes to it; for the angled joint the table of an independent
check (its own exact Hooke-joint model from a Lagrangian, five digits), eqs 19-20 about their
own orbit (the paper's law), and the Exudyn model (its own Floquet multipliers,
multibody/floquet.py) under each law."""

import math

import numpy as np
import pytest

from comparisons.points import growth_gamma, growth_points, straight
from multibody import make_model
from multibody.floquet import period_map
from reduced_models.hooke_exact import RigidExactHooke, reference_solution
from reduced_models.kinematics import p2_exact
from reduced_models.orbit import orbit_multipliers
from reduced_models.rigid import RigidLinear, RigidNonlinear
from reduced_models.stability import floquet
from ujoint.errors import InputError

# The independent check's table (laboratory, Gamma = 0.0008, zone I centre nu = 0.066938,
# largest growth per revolution): (bearing law, load law) -> growth
TABLE_NU, TABLE_GAMMA = 0.066938, 0.0008
TABLE = {("moving-axes", "driving-torque"): 0.28384,
         ("fixed-axes", "driving-torque"): 0.28750,
         ("fixed-axes", "nominal-power"): 0.29820,
         ("fixed-axes", "constant"): 0.30090}


def _top(r):
    return float(np.max(r.growth_per_revolution))


def _law(case, bearing, law):
    return case.with_idealization(bearing=bearing, load_law=law)


def test_kinematics_inverse_and_half_turn_symmetry(lab):
    """The bearing-end state and the joint state are inverse maps; and the joint state x at
    tau and -x - offset at tau + pi put the shaft in the same lateral state."""
    m = RigidExactHooke(lab)
    x = np.array([0.03, -0.02, 0.01, 0.004])
    for tau in (0.0, 1.3, math.pi):
        z = m.lateral(x, tau)
        assert np.allclose(m.state(z, tau, guess=x[:2] * 0.5), x, atol=1e-10)
        assert np.allclose(m.lateral(-x - m.offset, tau + math.pi), z, atol=1e-12)


def test_undeflected_spin_is_hookes_ratio(lab):
    """Undeflected joint, no load: the driven spin is Hooke's ratio, whose extremes over a
    turn are cos(theta) and 1 / cos(theta) (theta the joint angle)."""
    m = RigidExactHooke(lab)
    theta = math.acos(m.K[2])
    tau = np.linspace(0.0, math.pi, 721)
    x = np.array([m.state(np.zeros(4), t) for t in tau]).T  # axis held undeflected
    spin = m.observe(x, tau=tau, nu=0.05, gamma=0.0)["spin"]
    assert spin.min() == pytest.approx(math.cos(theta), rel=1e-6)  # 721 samples
    assert spin.max() == pytest.approx(1.0 / math.cos(theta), rel=1e-6)
    # and sample by sample the exact ratio (tests/test_kinematics.py checks it against a
    # yoke-arm vector construction)
    assert np.max(np.abs(spin - p2_exact(tau, lab.alpha0, lab.delta0))) < 1e-12


@pytest.mark.parametrize("law", ["driving-torque", "nominal-power", "measured-power"])
def test_fixed_step_flow_matches_adaptive_reference(lab, law):
    """The compiled fixed-step DOP853 over half a turn against scipy's adaptive DOP853 on the
    same right-hand side (rtol 1e-12): 1e-10 of the state's size."""
    m = RigidExactHooke(_law(lab, "moving-axes", law))
    x0 = np.array([0.01, -0.02, 0.003, 0.001])
    got = m.flow(0.067, 0.0008, x0, 0.0, math.pi)[0]
    want = reference_solution(m, 0.067, 0.0008, x0, math.pi)
    assert np.max(np.abs(got - want)) < 1e-10 * np.max(np.abs(want))


@pytest.mark.parametrize("bearing", ["moving-axes", "fixed-axes"])
@pytest.mark.parametrize("law", ["driving-torque", "nominal-power", "constant",
                                 "measured-power"])
def test_straight_joint_every_law_reduces_to_eq21(lab, bearing, law):
    """Straight joint: the steady motion is the axis, and the laws differ only at second order
    in the tilt, so every law and bearing law linearizes to eq 21 (zone I at the growth
    torque, 2e-5 per revolution)."""
    sc, g = straight(lab), growth_gamma(lab)
    nu = growth_points(lab, g)["zone I (principal nu1)"]
    r = orbit_multipliers(RigidExactHooke(_law(sc, bearing, law)), nu, g)
    ref = float(floquet(RigidLinear(sc), nu, g).growth_per_revolution()[0])
    assert _top(r) == pytest.approx(ref, abs=2e-5)
    assert r.settings["orbit_deg"] < 1e-6


@pytest.mark.parametrize("load", ["axial", "semitangential"])
def test_straight_joint_load_directions_reduce_to_eq21(lab, load):
    """The load's direction at a straight joint: eq 21 with its circulatory term scaled by
    (2 f - 1) (f = 0 axial, 1/2 semitangential; docs/torque.md), at a stable point below zone
    I, where the circulatory term decides the slow decay or growth."""
    sc = straight(lab).with_idealization(load=load, load_law="constant")
    r = orbit_multipliers(RigidExactHooke(sc), 0.05, 0.0008)
    ref = float(floquet(RigidLinear(sc), 0.05, 0.0008).growth_per_revolution()[0])
    assert _top(r) == pytest.approx(ref, abs=2e-5)


@pytest.mark.parametrize("key", list(TABLE))
def test_angled_joint_reproduces_the_independent_table(lab, key):
    """The laboratory's 10/10 deg joint: each law's zone I growth about the deflected steady
    motion (2 deg) against the independent check's, 1e-4 relative (its five digits)."""
    r = orbit_multipliers(RigidExactHooke(_law(lab, *key)), TABLE_NU, TABLE_GAMMA)
    assert _top(r) == pytest.approx(TABLE[key], rel=1e-4)
    assert 1.5 < r.settings["orbit_deg"] < 2.5
    assert r.error_estimate < 1e-8


@pytest.mark.parametrize("bearing", ["moving-axes", "fixed-axes"])
def test_eqs_19_20_about_their_orbit_are_the_exact_joint_under_the_papers_law(lab, bearing):
    """Eqs 19-20 take the spin from the undeflected joint and the moment from eq 18: the
    paper's law. About their own orbit they agree with the exact joint under that law to
    1e-4 relative (measured 7e-6); they are not the exact joint under the other laws (which
    move zone I by 4-13 %)."""
    case = _law(lab, bearing, "driving-torque")
    nl = orbit_multipliers(RigidNonlinear(case), TABLE_NU, TABLE_GAMMA)
    ex = orbit_multipliers(RigidExactHooke(case), TABLE_NU, TABLE_GAMMA)
    assert _top(nl) == pytest.approx(_top(ex), rel=1e-4)
    other = orbit_multipliers(RigidExactHooke(_law(lab, bearing, "nominal-power")),
                              TABLE_NU, TABLE_GAMMA)
    assert abs(_top(other) / _top(nl) - 1) > 0.03


def test_eqs_19_20_differ_from_the_exact_joint_by_their_spin_term_alone():
    """On a large orbit (automotive, zone I centre, Gamma = 2e-4: 12.7 deg) eqs 19-20 and the
    exact joint differ by 7.8e-4 per revolution. The paper's eqs 7-8 take the spin about the
    shaft axis as the undeflected joint's Omega p2 (eq 6), where the exact joint has the
    deflected one's; that term enters with the spin inertia eta alone, so the difference
    must be proportional to eta (the growth itself hardly moves) and vanish with it."""
    from ujoint.cases import load_case

    auto, nu, g = load_case("automotive"), 0.0361367, 2e-4

    def gap(f):
        c = auto.replace(inertia_ratio_given=auto.eta * f)
        nl = orbit_multipliers(RigidNonlinear(c), nu, g)
        ex = orbit_multipliers(RigidExactHooke(c), nu, g)
        return _top(ex) - _top(nl), _top(ex)

    (d1, top1), (d10, top10) = gap(1.0), gap(0.1)
    assert d1 > 5e-4  # the size that failed the angled-joint check at the case's eta
    assert d1 / d10 == pytest.approx(10.0, rel=0.05)
    assert abs(top1 - top10) < 0.01 * top1


@pytest.mark.parametrize("law", ["driving-torque", "nominal-power", "constant",
                                 "measured-power"])
def test_exudyn_rigid_under_each_law_is_the_exact_joint(lab, law):
    """exudyn-rigid's own multipliers (perturbed runs about its steady motion; the paper's
    law by a servo on the load that holds the drive constraint's torque at T0) against the
    exact joint under the same law: 1e-4 relative (measured <= 5e-5)."""
    case = _law(lab, "fixed-axes", law)
    ex = orbit_multipliers(RigidExactHooke(case), TABLE_NU, TABLE_GAMMA)
    mb = period_map(make_model("exudyn-rigid", case), TABLE_NU, TABLE_GAMMA, step_check=False)
    assert _top(mb) == pytest.approx(_top(ex), rel=1e-4)


def test_servo_holds_the_driving_torque(lab):
    """The paper's law in Exudyn: after the ramp the driving torque stays at T0 to 1e-4 of
    it, while the load torque follows the joint, swinging by 7 % of T0 over a turn (so the
    residual is not met trivially by a constant load). That it is the paper's law, and not
    only a steady driving torque, is shown by the multipliers against the exact joint."""
    from multibody.simulate import simulate

    m = make_model("exudyn-rigid", _law(lab, "fixed-axes", "driving-torque"))
    r = simulate(m, TABLE_NU, TABLE_GAMMA, 4)
    assert r.settings["driving_torque_residual"] < 1e-4
    after = r.revolutions > 2.2
    T0 = lab.torque(TABLE_GAMMA)
    o = r.outputs
    assert np.ptp(o["load_torque"][after]) / T0 > 0.05
    assert np.ptp(o["torque"][after]) / T0 < 2e-4


def test_refusals_name_the_model_and_the_field(lab):
    """Each model refuses what it does not implement, naming itself and the field."""
    with pytest.raises(InputError, match=r"rigid-nonlinear does not implement "
                                         r"idealization.load_law = 'constant'"):
        RigidNonlinear(lab.with_idealization(load_law="constant"))
    beam = make_model("exudyn-beam", lab, elements=8)  # at rest the load law does not act
    with pytest.raises(InputError, match=r"exudyn-beam does not implement "
                                         r"idealization.load_law = 'driving-torque'"):
        beam.build(0.05, 0.0008)
    with pytest.raises(InputError, match=r"rigid-linear does not implement "
                                         r"idealization.load_law = 'measured-power'"):
        RigidLinear(lab.with_idealization(load_law="measured-power"))
    with pytest.raises(InputError, match="idealization.load_law must be one of"):
        lab.with_idealization(load_law="power")


def test_bad_input(lab):
    with pytest.raises(InputError, match="gamma"):
        orbit_multipliers(RigidExactHooke(lab), 0.07, -1.0)
    with pytest.raises(InputError, match="cross_inertia"):
        RigidExactHooke(lab, cross_inertia=-1.0)


@pytest.mark.parametrize("key", list(TABLE))
def test_the_table_from_the_cli(key):
    """The same numbers through ``ujoint floquet``, rigid-exact under each law, and
    exudyn-rigid under the fixed-axes nominal-power law (its former default)."""
    import json

    from cli_inprocess import run_cli

    bearing, law = key
    args = ["floquet", "--case", "lab", "--nu", str(TABLE_NU), "--gamma", str(TABLE_GAMMA),
            "--bearing-law", bearing, "--load-law", law, "--json"]
    models = ["rigid-exact"] + (["exudyn-rigid"] if key == ("fixed-axes", "nominal-power") else [])
    for model in models:
        code, out, err = run_cli(*args, "--model", model)
        assert code == 0, err
        doc = json.loads(out)
        assert doc["idealization"]["load_law"] == law and doc["idealization"]["bearing"] == bearing
        assert doc["multipliers"][0]["growth_per_revolution"] == pytest.approx(TABLE[key], rel=1e-4)
