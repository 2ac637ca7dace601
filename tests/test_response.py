"""Direct integration: two methods against each other, closed forms, the paper's sections 7-8."""

import math

import numpy as np
import pytest

from reduced_models import FlexibleLinear, RigidLinear, RigidNonlinear
from reduced_models.frequencies import natural_frequencies
from reduced_models.response import simulate
from ujoint.errors import InputError, SolverError


@pytest.mark.parametrize("make", [RigidLinear, lambda c: FlexibleLinear(c, 3)])
@pytest.mark.parametrize("nu", [0.0605, 0.8])
def test_period_map_equals_plain_integration(lab, make, nu):
    model = make(lab)
    x0 = np.zeros(2 * model.n_dof)
    x0[0] = 0.01
    a = simulate(model, nu, 0.0002, 12, x0, method="dop853", rtol=1e-11, atol=1e-14)
    b = simulate(model, nu, 0.0002, 12, x0, method="period-map", rtol=1e-11, atol=1e-14)
    assert np.max(np.abs(a.x - b.x)) < 1e-6 * np.max(np.abs(a.x))


def test_free_vibration_closed_form(lab):
    case = lab.replace(cx=0.0, cy=0.0, inertia_ratio_given=1e-15)
    nu, g0 = 0.3, 0.02
    r = simulate(RigidLinear(case), nu, 0.0, 5, np.array([g0, 0, 0, 0]), rtol=1e-12, atol=1e-15)
    ref = g0 * np.cos(math.sqrt(case.Ky_t) * r.tau / nu)
    assert np.max(np.abs(r.outputs["gamma"] - ref)) < 1e-9


def test_steady_forced_response_harmonic_balance(lab):
    """Small Gamma: the parametric terms are O(Gamma) smaller than the forcing, so the
    steady state is the harmonic-balance solution at frequencies 0 and 2 (per tau)."""
    nu, gamma = 0.04, 1e-6
    model = RigidLinear(lab)
    pc = model.coefficients(nu, gamma)
    M, C, K = pc.constant()
    q0 = np.linalg.solve(K, pc.f0)
    Q = np.linalg.solve(-4 * M + 2j * C + K, pc.fc - 1j * pc.fs)
    x0 = np.concatenate([q0 + Q.real, (2j * Q).real])
    r = simulate(model, nu, gamma, 10, x0, rtol=1e-11, atol=1e-16)
    ref = q0[:, None] + np.real(Q[:, None] * np.exp(2j * r.tau))
    err = np.max(np.abs(r.x[:2] - ref)) / np.max(np.abs(ref))
    assert err < 1e-3


def test_nonlinear_equals_linear_at_small_amplitude(lab):
    case = lab.replace(alpha0=0.0, delta0=0.0)
    x0 = np.array([1e-5, 2e-5, 0, 0])
    a = simulate(RigidLinear(case), 0.04, 0.0002, 20, x0, rtol=1e-11, atol=1e-16)
    b = simulate(RigidNonlinear(case), 0.04, 0.0002, 20, x0, rtol=1e-11, atol=1e-16)
    assert np.max(np.abs(a.x - b.x)) < 1e-4 * np.max(np.abs(a.x))


def test_fig15_linear_unbounded_nonlinear_bounded(lab):
    """Section 7: Gamma = 0.0002, nu = 0.067 is inside zone I. The paper's bounded amplitude
    is about 43 deg; ours is lower because of where nu = 0.067 sits in our zone (README)."""
    case = lab.replace(alpha0=0.0, delta0=0.0)
    x0 = np.radians([1.0, 1.0, 0, 0])
    lin = simulate(RigidLinear(case), 0.067, 0.0002, 150, x0)
    assert lin.peak("gamma", 0.1) > 100 * math.radians(1.0)
    nl = simulate(RigidNonlinear(case), 0.067, 0.0002, 400, x0)
    late = nl.peak("gamma", 0.5)
    assert math.radians(10) < late < math.radians(60)


def test_forced_resonance_at_half_natural_frequency(lab):
    """Eq 41: 2 nu = nu_n2 resonates; nu = 0.04 stays small (Figs 16, 18)."""
    nu_res = natural_frequencies(RigidLinear(lab)).nu_n[1] / 2
    res = simulate(RigidLinear(lab), nu_res, 0.0002, 400)
    off = simulate(RigidLinear(lab), 0.04, 0.0002, 400)
    assert res.amplitude("beta") > 20 * off.amplitude("beta")
    assert off.amplitude("beta") < math.radians(1.0)
    # initial linear growth: per-revolution peaks over the first 20 revolutions on a line
    r = res.revolutions
    peaks = np.array([np.max(np.abs(res.outputs["beta"][(r >= k) & (r < k + 1)])) for k in range(20)])
    fit = np.polyfit(np.arange(20), peaks, 1)
    assert np.max(np.abs(peaks - np.polyval(fit, np.arange(20)))) < 0.1 * peaks[-1]


def test_nonlinear_solver_failure_is_loud(lab):
    with pytest.raises(SolverError, match="laboratory, rigid-nonlinear, nu = 0.067"):
        simulate(RigidNonlinear(lab), 0.067, 0.05, 50, np.radians([5, 5, 0, 0]))


def test_bad_arguments(lab):
    with pytest.raises(InputError, match="nu"):
        simulate(RigidLinear(lab), -1.0, 0.0, 1)
    with pytest.raises(InputError, match="initial state"):
        simulate(RigidLinear(lab), 0.1, 0.0, 1, np.zeros(3))
    with pytest.raises(InputError, match="period-map"):
        simulate(RigidNonlinear(lab), 0.1, 0.0, 1, method="period-map")


def test_save_and_plot(lab, tmp_path):
    r = simulate(FlexibleLinear(lab, 2), 0.0605, 0.0002, 3)
    r.save(tmp_path / "run.npz")
    data = np.load(tmp_path / "run.npz")
    assert np.array_equal(data["x"], r.x) and "out_U@0.5" in data
    from reduced_models.plotting import save

    save(r.plot(["U@0.5", "V@0.5"]), tmp_path / "run.png")
    assert (tmp_path / "run.png").stat().st_size > 5000
