"""Driveline kinematics (ujoint.driveline) against closed forms.

References, derived by hand from the single joint's relation (the output arm's projection
angle chi on its shaft's plane obeys tan chi = tan theta / cos beta, theta the input arm's
angle from the bend plane), composed joint by joint; none of them uses the chain's vector
construction:

* one joint: omega / Omega = cos b / (1 - sin^2 b cos^2 tau);
* two joints in one plane, forks in phase (Z or W): tan psi_2 = (cos b2 / cos b1) tan tau,
  so omega_2 = k / (cos^2 tau + k^2 sin^2 tau) with k = cos b2 / cos b1: constant velocity
  for b1 = b2, else the fluctuation of one joint of cos b_e = cos b1 / cos b2;
* a yoke phase error phi on the intermediate shaft: the second joint's input arm at
  theta = psi_1 + pi / 2 + phi, omega_2 = c2 / (1 - s2^2 cos^2 theta) * omega_1;
  to second order its residual angle is b sqrt(2 |sin phi|) (two phasors b^2 e^(2i.)
  2 phi apart).
"""

import math

import numpy as np
import pytest

from ujoint.driveline import Chain, Joint, equivalent_angle
from ujoint.errors import InputError

TAU = np.linspace(0.0, 2.0 * math.pi, 2001)
B = math.radians(10.0)


def one_joint(tau, b, plane=0.0):
    """Speed ratio of one joint bent by b in the plane at ``plane`` from the driver's arm at
    tau = 0."""
    return math.cos(b) / (1.0 - math.sin(b) ** 2 * np.cos(tau - plane) ** 2)


@pytest.mark.parametrize("joints", [
    [Joint(B, 0.0), Joint(B, math.pi)],                      # Z, one plane
    [Joint(B, 0.0), Joint(B, 0.0)],                          # W
    [Joint(B, 0.7), Joint(B, 0.7 + math.pi)],                # Z in a turned plane
    [Joint(B, 0.0), Joint(B, math.pi + 0.4, phase=0.4)],     # planes 0.4 apart, phase to match
], ids=["Z", "W", "Z-turned-plane", "relative-phase-zero"])
def test_equal_angles_in_phase_give_constant_velocity(joints):
    """Equal angles and zero relative phase (Fischer and Paul: the yoke phase minus the
    angle between the two bend planes): the output turns at the driver's speed to round-off,
    while the intermediate shaft still runs from cos b to 1 / cos b like one joint."""
    k = Chain(joints).kinematics(TAU)
    assert np.max(np.abs(k.speed[-1] - 1.0)) < 1e-12
    assert np.max(np.abs(k.speed[1] - one_joint(TAU, B, joints[0].plane))) < 1e-12
    assert Chain(joints).second_order_residual_angle() < 1e-6


def test_planes_apart_without_the_phase_leave_a_residual():
    k = Chain([Joint(B, 0.0), Joint(B, math.pi + 0.4)]).speed(TAU)
    assert np.ptp(k) > 0.01


@pytest.mark.parametrize("a0, d0", [(10.0, 10.0), (10.0, 0.0), (3.0, 25.0), (0.0, 7.0)])
def test_one_joint_is_the_paper_joint(a0, d0):
    """A chain of the paper's one joint (compound angles alpha0, delta0) runs at the single-
    joint model's exact ratio (reduced_models.kinematics.p2_exact, itself checked against a
    yoke-arm construction) and, for a plane bend, at the textbook closed form."""
    from reduced_models.kinematics import p2_exact

    a, d = math.radians(a0), math.radians(d0)
    w = Chain([Joint.from_paper(a, d)]).speed(TAU)
    assert np.max(np.abs(w - p2_exact(TAU, a, d))) < 1e-12
    if d0 == 0.0:
        assert np.max(np.abs(w - one_joint(TAU, a))) < 1e-12


@pytest.mark.parametrize("b1, b2", [(8.0, 5.0), (12.0, 3.0), (4.0, 6.0)])
def test_unequal_angles_in_phase_against_the_closed_form(b1, b2):
    b1, b2 = math.radians(b1), math.radians(b2)
    ch = Chain([Joint(b1, 0.0), Joint(b2, math.pi)])
    k = math.cos(b2) / math.cos(b1)
    ref = k / (np.cos(TAU) ** 2 + k ** 2 * np.sin(TAU) ** 2)
    assert np.max(np.abs(ch.speed(TAU) - ref)) < 1e-12
    f = ch.fluctuation()
    assert f["fluctuation"] == pytest.approx(abs(k - 1.0 / k), abs=1e-6)
    be = math.degrees(math.acos(min(k, 1.0 / k)))  # cos b_e = cos b1 / cos b2 (b1 > b2)
    assert f["equivalent_angle_deg"] == pytest.approx(be, abs=1e-6)
    # the industry's sum: b_e^2 = |b1^2 - b2^2| to second order
    est = ch.second_order_residual_angle()
    assert est == pytest.approx(math.degrees(math.sqrt(abs(b1 ** 2 - b2 ** 2))), rel=1e-12)
    assert abs(est - be) < 0.02 * be  # O(angle^2) apart


@pytest.mark.parametrize("phi_deg", [2.0, 15.0, 90.0])
def test_a_phasing_error_against_the_closed_form(phi_deg):
    phi = math.radians(phi_deg)
    b = math.radians(6.0)
    ch = Chain([Joint(b, 0.0), Joint(b, math.pi, phase=phi)])
    c, s = math.cos(b), math.sin(b)
    psi1 = np.arctan2(np.sin(TAU), c * np.cos(TAU))
    w1 = one_joint(TAU, b)
    theta = psi1 + 0.5 * math.pi + phi
    ref = c / (1.0 - s ** 2 * np.cos(theta) ** 2) * w1
    assert np.max(np.abs(ch.speed(TAU) - ref)) < 1e-12
    # the residual fluctuation: the closed form's extremes on a fine grid, refined
    from scipy.optimize import minimize_scalar

    def closed(t):
        p = math.atan2(math.sin(t), c * math.cos(t))
        return c / (1 - s ** 2 * math.cos(p + 0.5 * math.pi + phi) ** 2) * float(one_joint(t, b))

    fine = np.linspace(0, 2 * math.pi, 20001)
    vals = np.array([closed(t) for t in fine])
    ext = []
    for sign in (1, -1):
        i = int(np.argmax(sign * vals))
        r = minimize_scalar(lambda t: -sign * closed(t), bounds=(fine[i] - 1e-3, fine[i] + 1e-3),
                            method="bounded", options={"xatol": 1e-12})
        ext.append(-sign * r.fun)
    assert ch.fluctuation()["fluctuation"] == pytest.approx(ext[0] - ext[1], abs=1e-6)
    # second order: b sqrt(2 |sin phi|)
    est = ch.second_order_residual_angle()
    assert est == pytest.approx(math.degrees(b * math.sqrt(2 * abs(math.sin(phi)))), rel=1e-9)


def test_every_shaft_turns_once_per_turn():
    """Any chain (angles, planes and phases drawn at will): every shaft's mean speed ratio
    is 1 and its angle advances by one turn per driver turn."""
    ch = Chain([Joint.from_degrees(8, 17, 11), Joint.from_degrees(5, 115, 29),
                Joint.from_degrees(8, 57, 63)])
    n = 4096
    t = np.linspace(0.0, 2.0 * math.pi, n + 1)
    k = ch.kinematics(t)
    assert np.max(np.abs(k.speed[:, :-1].mean(axis=1) - 1.0)) < 1e-12  # a trigonometric series
    assert np.max(np.abs((k.angle[:, -1] - k.angle[:, 0]) - 2 * math.pi)) < 1e-12


@pytest.mark.parametrize("second, order", [((0.6, 180.0, 0.0), 2), ((1.0, 180.0, 30.0), 4)],
                         ids=["unequal-angles", "phase-error"])
def test_the_second_order_sum_converges_to_the_exact_residual(second, order):
    """The estimate's relative error against the exact residual angle falls as angle^2 for
    unequal angles (x 4 per doubled angle) and as angle^4 for a phase error of equal angles
    (x 16: the joints' second-order corrections are equal there and cancel)."""
    errs = []
    for deg in (1.0, 2.0, 4.0):
        ch = Chain([Joint.from_degrees(deg),
                    Joint.from_degrees(second[0] * deg, second[1], second[2])])
        exact = ch.fluctuation()["equivalent_angle_deg"]
        errs.append(abs(ch.second_order_residual_angle() / exact - 1.0))
    assert errs[0] < 1e-4
    for lo, hi in zip(errs, errs[1:]):
        assert hi / lo == pytest.approx(2 ** order, rel=0.05)


def test_equivalent_angle_of_one_joint():
    for deg in (0.5, 10.0, 30.0):
        b = math.radians(deg)
        assert equivalent_angle(1 / math.cos(b) - math.cos(b)) == pytest.approx(deg, rel=1e-12)
        assert Chain([Joint.from_degrees(deg)]).fluctuation()["equivalent_angle_deg"] == \
            pytest.approx(deg, rel=1e-9)


@pytest.mark.parametrize("joints, field", [
    ([], "at least one joint"),
    ([Joint.from_degrees(10), Joint.from_degrees(50)], "joint 2 angle 50 deg"),
    ([Joint(float("nan"))], "joint 1 angle must be finite"),
    ([Joint(0.1, phase=float("inf"))], "joint 1 phase must be finite"),
    ([Joint.from_degrees(-1)], "joint 1 angle -1 deg"),
])
def test_bad_chains_name_the_joint(joints, field):
    with pytest.raises(InputError, match=field) as e:
        Chain(joints, source="prop.toml")
    assert str(e.value).startswith("prop.toml: ")


def test_equivalent_angle_refuses_a_negative_fluctuation():
    with pytest.raises(InputError, match="fluctuation must be >= 0"):
        equivalent_angle(-0.1)
