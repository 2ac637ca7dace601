"""Rigid models: eq 21 transcribed independently; the non-linear model linearizes to it."""

import numpy as np
import pytest

from reduced_models.rigid import RigidLinear, RigidNonlinear


def eq21(case, nu, gamma, tau):
    """Eq 21 as printed (damping C~y, C~x per erratum 2), p2 = 1 for alpha0 = delta0 = 0.

    Returns A (first order) and the forcing g for x = (gamma, beta, gamma', beta').
    """
    Cm = nu * np.array([[case.Cy_t, case.eta * nu], [-case.eta * nu, case.Cx_t]])
    K = (np.diag([case.Ky_t, case.Kx_t]) + gamma * np.array([[0, 1], [-1, 0]])
         + gamma * np.sin(2 * tau) * np.array([[-1, 0], [0, 1]])
         + gamma * np.cos(2 * tau) * np.array([[0, 1], [1, 0]]))
    F = gamma * np.array([[np.sin(2 * tau), -(1 + np.cos(2 * tau))],
                          [1 - np.cos(2 * tau), -np.sin(2 * tau)]]) @ np.array([case.delta0, case.alpha0])
    A = np.zeros((4, 4))
    A[:2, 2:] = np.eye(2)
    A[2:, :2] = -K / nu**2
    A[2:, 2:] = -Cm / nu**2
    return A, np.concatenate([[0, 0], F / nu**2])


def complex_step_jacobian(f, tau, x, h=1e-30):
    J = np.empty((len(x), len(x)))
    for k in range(len(x)):
        dx = np.zeros(len(x), complex)
        dx[k] = 1j * h
        J[:, k] = np.imag(f(tau, x + dx)) / h
    return J


@pytest.mark.parametrize("bearing", ["moving-axes", "fixed-axes"])
@pytest.mark.parametrize("tau", [0.0, 0.3, 1.1, 2.0, 2.9])
def test_nonlinear_jacobian_at_origin_is_eq21(lab, bearing, tau):
    case = lab.replace(alpha0=0.0, delta0=0.0).with_idealization(bearing=bearing)
    nu, gamma = 0.37, 0.0011
    f = RigidNonlinear(case).rhs(nu, gamma)
    J = complex_step_jacobian(f, tau, np.zeros(4))
    A, _ = eq21(case, nu, gamma, tau)
    assert np.max(np.abs(J - A)) <= 1e-8 * np.max(np.abs(A))


@pytest.mark.parametrize("tau", [0.2, 1.3, 2.6])
def test_linear_model_state_matrix_is_eq21(lab, tau):
    case = lab.replace(alpha0=0.0, delta0=0.0)
    A, g = eq21(case, 0.08, 0.0008, tau)
    pc = RigidLinear(case).coefficients(0.08, 0.0008)
    assert np.allclose(pc.state_matrix(tau), A, rtol=1e-13, atol=1e-15)


@pytest.mark.parametrize("tau", [0.2, 1.3, 2.6])
def test_forcing_of_linear_model_is_eq21(lab, tau):
    nu, gamma = 0.06, 0.0002
    _, g = eq21(lab, nu, gamma, tau)
    pc = RigidLinear(lab).coefficients(nu, gamma)
    assert np.allclose(pc.forcing_state(tau), g, rtol=1e-13, atol=0)


def test_nonlinear_forcing_matches_eq21_for_small_joint_angles(lab):
    nu, gamma = 0.06, 0.0002
    errs = []
    for eps in (1e-3, 5e-4):
        case = lab.replace(alpha0=eps, delta0=0.6 * eps)
        f = RigidNonlinear(case).rhs(nu, gamma)
        worst = 0.0
        for tau in np.linspace(0, np.pi, 7):
            _, g = eq21(case, nu, gamma, tau)
            worst = max(worst, np.max(np.abs(f(tau, np.zeros(4)) - g)) / np.max(np.abs(g)))
        errs.append(worst)
    # The forcing is odd in the joint angles, so the next term is cubic: the relative
    # error is O(angle^2) and drops 4x when the angles halve.
    assert errs[0] < 1e-4
    assert 3.6 < errs[0] / errs[1] < 4.4


def test_nonlinear_rhs_is_eq19_20_at_a_large_state(lab):
    """Direct transcription of eqs 19-20 (C~x in eq 20) at a non-small state, with the
    joint moment taken from the model: checks the inertia and bearing terms."""
    m = RigidNonlinear(lab.replace(alpha0=0.0, delta0=0.0))
    nu, gamma, tau = 0.3, 0.0, 0.7  # Gamma = 0 isolates eqs 19-20 without M~
    g, b, gd, bd = 0.4, -0.3, 0.2, 0.5
    c, eta = lab, lab.eta
    gdd = (-c.Ky_t * np.sin(g) * np.cos(b) - c.Cy_t * nu * gd
           - (1 - eta) * bd**2 * nu**2 * np.cos(g) * np.sin(g) - eta * bd * nu**2 * np.cos(g)) / nu**2
    bdd = (-c.Kx_t * np.sin(b) - c.Cx_t * nu * bd * np.cos(g)
           - (eta - 2) * bd * gd * nu**2 * np.sin(g) + eta * gd * nu**2) / (nu**2 * np.cos(g))
    out = m.rhs(nu, gamma)(tau, np.array([g, b, gd, bd]))
    assert out[2] == pytest.approx(gdd, rel=1e-13)
    assert out[3] == pytest.approx(bdd, rel=1e-13)


@pytest.mark.parametrize("bearing", ["moving-axes", "fixed-axes"])
def test_the_compiled_period_map_of_eqs_19_20_is_the_python_right_hand_sides(lab, bearing):
    """The compiled fixed-step map of eqs 19-20 (reduced_models._hooke_kernel.eqs_19_20, the steady
    states' and orbit multipliers' map) against DOP853 at rtol 1e-12 over the numpy
    right-hand side RigidNonlinear.rhs, a separate implementation: the same map to 1e-11
    of the state (measured 8e-13) at a 1 deg joint near the forced resonance, in zone I
    and at a high speed, from states up to 0.5 rad and rates up to 0.3 per tau; and the
    orbit multipliers in zone I to 1e-9 (measured 8e-11)."""
    import math

    from scipy.integrate import solve_ivp

    from reduced_models.orbit import orbit_multipliers

    case = lab.with_idealization(bearing=bearing).replace(alpha0=math.radians(1.0),
                                                         delta0=math.radians(1.0))
    m = RigidNonlinear(case)
    X = np.random.default_rng(1).uniform(-1, 1, (4, 4)) * np.array([0.5, 0.5, 0.3, 0.3])
    for nu, g in ((0.0591, 0.0002), (0.0669, 0.0008), (0.5, 0.001)):
        f = m.rhs(nu, g)
        ref = np.array([solve_ivp(f, (0, math.pi), x, method="DOP853", rtol=1e-12,
                                  atol=1e-15).y[:, -1] for x in X])
        assert np.max(np.abs(m.fixed_step_map(nu, g)(X) - ref)) < 1e-11 * np.max(np.abs(ref))
    compiled = orbit_multipliers(m, 0.0669, 0.0008)
    m.fixed_step_map = lambda *args: None  # the DOP853 map over the same right-hand side
    python = orbit_multipliers(m, 0.0669, 0.0008)
    assert compiled.settings["steps_per_half_turn"] > 0
    assert np.max(np.abs(compiled.multipliers - python.multipliers)) < 1e-9
