"""Hooke-joint kinematics against independent constructions."""

import numpy as np
import pytest

from reduced_models import kinematics as k

TAU = np.linspace(0.0, 2 * np.pi, 721)


def _rot_y(a):
    return np.array([[np.cos(a), 0, np.sin(a)], [0, 1, 0], [-np.sin(a), 0, np.cos(a)]])


def _rot_x(a):
    return np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])


def _driven_angle_by_vectors(tau, a0, d0):
    """Driven yoke arm a2 = k x a1 / |k x a1| measured about k from the driven y axis."""
    R0 = _rot_y(a0) @ _rot_x(d0)
    kk, xx, yy = R0[:, 2], R0[:, 0], R0[:, 1]
    a1 = np.stack([np.cos(tau), np.sin(tau), np.zeros_like(tau)], axis=1)
    a2 = np.cross(kk, a1)
    a2 /= np.linalg.norm(a2, axis=1)[:, None]
    # a2 = (-sin psi) x + (cos psi) y
    return np.unwrap(np.arctan2(-(a2 @ xx), a2 @ yy))


def test_exact_ratio_is_derivative_of_driven_angle():
    a0, d0 = np.radians(25), np.radians(-15)
    tau = np.linspace(0, 2 * np.pi, 20001)
    psi = _driven_angle_by_vectors(tau, a0, d0)
    dpsi = np.gradient(psi, tau, edge_order=2)
    assert np.max(np.abs(dpsi - k.p2_exact(tau, a0, d0))) < 1e-6
    assert psi[-1] - psi[0] == pytest.approx(2 * np.pi, abs=1e-12)  # one turn per turn


@pytest.mark.parametrize("a0, d0", [(25, -15), (10, 10), (0, 30), (40, 0)])
def test_driven_angle_is_the_vector_construction(a0, d0):
    """The public closed form psi = atan2(b, a) of the driven angle (whose derivative
    p2_exact is) against the yoke-arm vectors, over two turns, unwrapped; scalars too."""
    a0, d0 = np.radians(a0), np.radians(d0)
    tau = np.linspace(0.0, 4 * np.pi, 2001)
    assert np.max(np.abs(k.driven_angle(tau, a0, d0) - _driven_angle_by_vectors(tau, a0, d0))) < 1e-12
    assert np.shape(k.driven_angle(0.3, a0, d0)) == ()
    assert float(k.driven_angle(0.3, a0, d0)) == pytest.approx(
        _driven_angle_by_vectors(np.array([0.3]), a0, d0)[0], abs=1e-14)


def test_single_angle_classic_formula():
    # Textbook: omega2/omega1 = cos(b) / (1 - sin^2(b) cos^2(tau)) for a joint angle b.
    b = np.radians(20)
    ref = np.cos(b) / (1 - np.sin(b) ** 2 * np.cos(TAU) ** 2)
    assert np.allclose(k.p2_exact(TAU, b, 0.0), ref, rtol=1e-14)


@pytest.mark.parametrize("form", ["second-order"])
def test_second_order_form_error_is_fourth_order(form):
    errs = []
    for eps in (0.2, 0.1, 0.05):
        p2 = k.speed_ratios(TAU, eps, 0.6 * eps, form)[1]
        errs.append(np.max(np.abs(p2 - k.p2_exact(TAU, eps, 0.6 * eps))))
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    assert np.all(ratios > 14) and np.all(ratios < 18)  # 2^4 = 16


def test_printed_eq6_is_off_by_a_constant_of_second_order():
    """Erratum: eq 6 has mean 1 - (a^2 + d^2)/2; the true ratio has mean exactly 1."""
    a0, d0 = np.radians(10), np.radians(10)
    tau = np.linspace(0, np.pi, 4001)[:-1]
    assert np.mean(k.p2_exact(tau, a0, d0)) == pytest.approx(1.0, abs=1e-12)
    diff = k.p2_paper(tau, a0, d0) - k.p2_second_order(tau, a0, d0)
    assert np.allclose(diff, -(a0**2 + d0**2) / 2, atol=1e-14)


def test_torque_ratio_is_power_consistent():
    a0, d0 = 0.3, 0.1
    p1, p2 = k.speed_ratios(TAU, a0, d0, "exact")
    assert np.allclose(p1 * p2, 1.0, rtol=1e-14)
    # and equals e_n.k2 / e_n.K from the exact moment (m_z2 with M e_n . K = T0)
    assert np.allclose(k.joint_moment(TAU, 0.0, 0.0, a0, d0)[2], p1, rtol=1e-12)


def _paper_en(tau, b, g, a0, d0):
    """Eqs 14-16 transcribed."""
    c, s = np.cos(tau), np.sin(tau)
    A = c * b - c * a0 * g * d0 + c * a0 - s * g - s * d0
    B = c - c * b * a0 + s * b * a0
    C = c * g * b + c * a0 * d0 + c * a0 * g + s - s * g * d0
    eps = np.sqrt(C**2 + B**2)
    return np.stack([-A * B / eps, -A * C / eps, eps])


def test_exact_normal_agrees_with_eqs_14_16_to_first_order():
    errs = []
    for e in (0.02, 0.01):
        ours = k.crosspiece_normal(TAU, 0.7 * e, -0.4 * e, e, 0.5 * e)
        errs.append(np.max(np.abs(ours - _paper_en(TAU, 0.7 * e, -0.4 * e, e, 0.5 * e))))
    assert errs[0] < 2e-3
    assert 3.0 < errs[0] / errs[1] < 5.0  # error is second order


def test_moment_is_along_normal_with_driving_component_T0():
    b, g, a0, d0 = 0.2, -0.3, 0.25, 0.15
    m = np.array(k.joint_moment(TAU, b, g, a0, d0))
    en = k.crosspiece_normal(TAU, b, g, a0, d0)
    R = _rot_y(a0) @ _rot_x(d0) @ k.moving_frame(b, g)
    K_in_x2 = R.T @ np.array([0.0, 0.0, 1.0])
    assert np.allclose(K_in_x2 @ m, 1.0, rtol=1e-13)
    assert np.allclose(np.cross(m.T, en.T), 0.0, atol=1e-14)
    # normal is perpendicular to both crosspiece arms
    a1 = R.T @ np.stack([np.cos(TAU), np.sin(TAU), 0 * TAU])
    assert np.allclose(np.sum(en * a1, axis=0), 0.0, atol=1e-14)
