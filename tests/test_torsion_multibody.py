"""The multibody driveline (multibody/driveline.py) against the reduced family's chains:
zone edges and growth mode by mode, the orbit its period map linearizes, the static twist,
the crosses' start and the exact kinematics."""

import math

import numpy as np
import pytest
from chains import assert_multibody_zone_edges, rig, second_zone_middle, two_joints

from reduced_models.stability import zones
from reduced_models.torsion import TorsionLinear
from ujoint.driveline_case import load_driveline, parse_driveline


def test_the_multibody_chains_zone_edges_match_the_reduced_models():
    """The Mathieu node at a 10 deg joint in Exudyn (cross and yoke bodies, revolute joints,
    spring-dampers; its own Floquet map): the principal zone's edges within 1e-3 of the
    reduced model's (measured 5e-5: the integrator's period error at 400 steps a turn and
    the cross and yoke's 1e-5 inertia)."""
    d = two_joints(3.0, 10.0)
    z = zones(TorsionLinear(d), 0.0, 4.5, 4.7, n_scan=101).intervals
    assert len(z) == 1
    # each multibody edge within 1e-3 of the reduced one (the zone is 7e-3 wide)
    assert_multibody_zone_edges(d, z[0].nu_lo, z[0].nu_hi)


def test_the_multibody_chains_growth_matches_the_reduced_models_mode_by_mode():
    """A rig (motor on a coupling, a Z propeller shaft at 10 deg, a dynamometer's inertia
    and 100 N m): inside the principal zone of the second mode every multiplier's modulus
    of the Exudyn chain matches the reduced model's to 1e-4 (measured: 1.017728 against
    1.017793; an exact non-linear chain integrated on its own gives 1.017709)."""
    from multibody.driveline import ExudynTorsion, period_map

    d = rig(10.0)
    mid, red = second_zone_middle(d)
    mb = np.sort(np.abs(period_map(ExudynTorsion(d), mid, d.gamma_max).multipliers))[::-1]
    assert red[0] > 1.01
    assert mb == pytest.approx(red, abs=1e-4)


SPINDLE = """name = "spindle"
description = "W spindle drive, joints 4 and 2.5 deg"
[[joint]]
angle_deg = 4.0
[[shaft]]
name = "intermediate"
length = 0.9
youngs_modulus = 2.1e11
density = 7800.0
outer_radius = 0.03
inner_radius = 0.024
[[joint]]
angle_deg = 2.5
[[shaft]]
name = "spindle"
length = 0.4
youngs_modulus = 2.1e11
density = 7800.0
outer_radius = 0.035
inner_radius = 0.0
support = "rigid"
[driver]
stiffness = 3500.0
inertia = 0.03
[load]
kind = "inertia"
inertia = 0.05
torque = 40.0
[operating_range]
rpm_max = 6000.0
"""


def test_the_multibody_chains_multipliers_are_its_periodic_motions():
    """A W spindle drive with unequal joints (4 and 2.5 deg: the output keeps a residual
    2 Omega fluctuation that forces the torsion), 21 ppm inside its second mode's principal
    zone, where the multipliers depend on the motion they linearize: the run from the
    static twist oscillates freely (3e-3 rad/s per Omega) and its map put the zone 1.6 ppm
    off the exact chain's (spectral radius - 1 = 6.21e-4 against 6.37e-4 here). The Exudyn
    chain's map is its periodic motion's: the motion found is periodic when run again (to
    the perturbation, 1e-6), and Newton from a first guess 3 mrad and 0.01 Omega away
    finds the same multipliers to 1e-7 (their perturbation error is 2e-8)."""
    from multibody.driveline import DEFAULT_PERTURBATION, ExudynTorsion, period_map

    d = parse_driveline(SPINDLE)
    g, nu = d.gamma_from_torque(40.0), 1.434487308
    m = ExudynTorsion(d)
    a = period_map(m, nu, g)
    guess = np.zeros(6)
    guess[1], guess[4] = 3e-3, 1e-2 * nu * d.omega0
    b = period_map(m, nu, g, start=guess)
    x, y = m._states(nu, g, np.array(a.settings["orbit_start"]))
    r = y - x
    r[:3] -= math.pi  # every shaft half a turn on
    assert np.max(np.abs(r)) <= DEFAULT_PERTURBATION
    assert a.spectral_radius > 1.0005
    assert np.sort(np.abs(a.multipliers)) == pytest.approx(np.sort(np.abs(b.multipliers)), abs=1e-7)



def test_the_multibody_chain_carries_the_mean_torque_with_its_static_twist():
    """The Exudyn chain's nodes lag the source, on average over two turns, by the torque
    times the compliance from the source (a closed form of the springs in series), to 1 %:
    the load's torque acts against the rotation and with the size the file says."""
    from multibody.driveline import ExudynTorsion

    d = rig(3.0)
    T0 = d.torque(d.gamma_max)
    t, a, _ = ExudynTorsion(d).run(1.0, d.gamma_max, 4.0)
    lag = (a - d.omega0 * t[None, :])[:, len(t) // 2:].mean(axis=1)
    kd, kt, kp = d.driver.stiffness, d.shafts[0].torsional_spring, d.shafts[1].torsional_spring
    expected = -T0 * np.cumsum([1 / kd, 1 / kt, 1 / kp])
    assert lag == pytest.approx(expected, rel=1e-2)


def test_the_multibody_chain_starts_its_crosses_where_its_twisted_shafts_put_them():
    """Started at its static twist, every Exudyn cross has its arm a_j on the incoming
    shaft's turned arm and its arm b_j square to the outgoing axis, and every output yoke's
    arm on b_j: no constraint violated at t = 0 (its crosses and yokes at the untwisted
    kinematics narrowed the Z's coupling-mode zone by 5 % under 100 N m; the absolute-angle
    chain of this file decided it). Read from the assembled system, before any step."""
    import exudyn.utilities as eu

    from multibody.driveline import ExudynTorsion, _geometry
    from ujoint.rotations import rotation

    d = load_driveline("propshaft-z")
    m = ExudynTorsion(d)
    _, mbs, _, _, _ = m.build(0.18, d.gamma_max)
    F, kin, _ = _geometry(d)
    twist, _ = m.chain.static_twist(d.torque(d.gamma_max))

    def node_rotation(nd):
        ref = np.asarray(mbs.GetNodeParameter(nd, "referenceCoordinates"))[3:]
        ini = np.asarray(mbs.GetNodeParameter(nd, "initialCoordinates"))[3:]
        return np.asarray(eu.RotXYZ2RotationMatrix(ref + ini))

    bodies = [mbs.GetObject(i) for i in range(mbs.systemData.NumberOfObjects())]
    rigid = [b["nodeNumber"] for b in bodies if b["objectType"] == "RigidBody"]
    rot = [node_rotation(nd) for nd in rigid]
    # the order of creation: source, the nodes, then per joint its cross and its yoke
    n = len(m.chain.nodes)
    crosses = rot[1 + n::2][:len(d.joints)]
    yokes = rot[2 + n::2][:len(d.joints)]
    p_of = {j: p for p, _, _, j, _ in m.chain.springs if j is not None}
    for j, (Rc, Ry) in enumerate(zip(crosses, yokes), start=1):
        a, b = (x[:, 0] for x in kin.arms[j - 1])
        turned = 0.0 if p_of[j] is None else twist[p_of[j]]
        a1 = rotation(F[j - 1][:, 2], turned) @ a
        ca, cb = Rc[:, 0], Rc[:, 1]  # the cross's arms (its frame was [a, b, a x b])
        assert np.allclose(ca, a1, atol=1e-12)
        assert abs(cb @ F[j][:, 2]) < 1e-12
        assert np.allclose(Ry @ (F[j].T @ b), cb, atol=1e-12)  # the yoke's fork on b_j


@pytest.mark.parametrize("name", ["propshaft-z", "propshaft-w", "propshaft-phase-error"])
def test_the_multibody_chain_turns_as_the_exact_kinematics_say(name):
    """The rigid chain in Exudyn (crosses of joints, no springs; kinematically driven):
    every shaft's speed against ujoint.driveline.Chain's exact one, to the integrator's step
    error (second order: a quarter when the steps double; 7e-8 at 720 a turn); a Z or a W's
    output constant to 1e-10 (measured 2e-12 to 4e-12); the phase error's output
    fluctuation that of the exact speeds at the same instants, within twice the step error
    (measured 3e-9 of 9.53e-4)."""
    from multibody.driveline import kinematic_speeds

    d = load_driveline(name)
    errs = []
    for steps in (720, 1440):
        tau, w = kinematic_speeds(d, 1.0, steps)
        exact = d.chain().kinematics(tau).speed
        errs.append(np.max(np.abs(w - exact)))
    assert errs[0] < 1e-7 and 3.0 < errs[0] / errs[1] < 5.0
    out = np.ptp(w[-1])
    if name == "propshaft-phase-error":
        assert out == pytest.approx(np.ptp(exact[-1]), abs=2.0 * errs[1])
        assert out > 9e-4
    else:
        assert out < 1e-10

