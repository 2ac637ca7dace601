"""The tilt-spin coupling of an angled joint in the linear models (reduced_models/root_spin.py).

References from outside the code under test: the exact Hooke joint's kinematics (the spin
rate that rigid-exact's joint state gives for a tilt rate), the small-angle mean of
``c c^T`` worked out by hand, the dynamic inertia of a torsional rod fixed at one end and
free at the other (``Jz tan(x) / x``, x = kappa l), and the Exudyn beam's own multipliers
(the other model, measured by ``python benchmarks/beam_tilt_spin.py``: 32 Timoshenko
elements, its own Floquet with rho_inf 0.98, ten lateral modes)."""

import math

import numpy as np
import pytest

from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.fe import FiniteElementShaft
from reduced_models.hooke_exact import RigidExactHooke
from reduced_models.kinematics import tilt_spin, tilt_spin_mean
from reduced_models.multipliers import multipliers
from reduced_models.root_spin import RootSpin

# exudyn-beam at the laboratory case (10/10 deg joint), nu = 0.08, Gamma = 3e-5, load law
# nominal-power, fixed-axes bearing, elastic torsion: the bending pair near nu_n = 18.39
# (18.05 in the converged reduced models), growth per revolution of its two halves
BEAM_PAIR_4 = (-0.00420, -0.01296)
NU, GAMMA = 0.08, 3e-5


def _pair(r, lo, hi):
    sel = (r.mode_nu_n > lo) & (r.mode_nu_n < hi)
    return np.unique(np.round(np.asarray(r.growth_per_revolution)[sel], 7))[::-1]


@pytest.fixture(scope="module")
def beam_machine(lab):
    return lab.with_idealization(load_law="nominal-power", bearing="fixed-axes",
                                 torsion="elastic")


def test_tilt_spin_is_the_exact_joints_spin_per_tilt_rate(lab):
    """c(tau) against the exact joint: the spin rate (about the shaft's axis, per Omega) of
    the undeflected shaft given a tilt rate, by rigid-exact's inverse kinematics."""
    m = RigidExactHooke(lab)
    for tau in (0.0, 0.4, 1.3, 2.2):
        base = m.observe(m.state(np.zeros(4), tau)[:, None], tau=[tau], nu=0.05, gamma=0.0)
        got = []
        for j in (2, 3):
            z = np.zeros(4)
            z[j] = 1e-6
            x = m.state(z, tau)[:, None]
            spin = m.observe(x, tau=[tau], nu=0.05, gamma=0.0)["spin"][0]
            got.append((spin - base["spin"][0]) / 1e-6)
        assert np.allclose(got, tilt_spin(tau, lab.alpha0, lab.delta0), atol=1e-7)


def test_tilt_spin_mean_small_angles_and_its_axes(lab):
    """For small angles c = (A cos - B sin)(sin, -cos) (A, B the joint angles), whose mean
    c c^T is [[A^2/8 + 3 B^2/8, A B/4], [A B/4, 3 A^2/8 + B^2/8]]: for equal angles its
    principal axes are the diagonals, eigenvalues in the ratio 3 (at the laboratory's 10/10
    deg to within 1 %: the finite angle). A straight joint: zero."""
    A, B = 0.01, 0.004
    R = tilt_spin_mean(A, B)
    want = np.array([[A**2 / 8 + 3 * B**2 / 8, A * B / 4], [A * B / 4, 3 * A**2 / 8 + B**2 / 8]])
    assert np.allclose(R, want, rtol=2e-4)
    lam, vec = np.linalg.eigh(tilt_spin_mean(lab.alpha0, lab.delta0))
    assert lam[1] / lam[0] == pytest.approx(3.0, rel=0.05)
    assert abs(abs(vec[0, 0]) - math.sqrt(0.5)) < 1e-2
    assert np.all(tilt_spin_mean(0.0, 0.0) == 0.0)


def test_torsional_rods_have_the_dynamic_inertia_of_a_free_ended_rod(beam_machine):
    """The rods' coordinates eliminated at frequency omega leave the root the inertia
    Jz tan(x) / x (x = kappa l = (pi / 2) omega / omega_t), to 0.2 % below x = 1 with three
    modes, and the rigid Jz at omega -> 0."""
    spin = RootSpin(beam_machine)
    c = beam_machine
    m, k, g = spin.rod()
    wt = 0.5 * math.pi * math.sqrt(c.torsional_stiffness / c.polar_inertia_per_length) / c.length
    for x in (0.05, 0.4, 0.76, 1.0):
        w = 2.0 * x / math.pi * wt
        jeff = c.Jz + float(np.sum(g**2 * w**2 / (k - m * w**2)))
        assert jeff == pytest.approx(c.Jz * math.tan(x) / x, rel=2e-3)


@pytest.mark.parametrize("make", [lambda c: FiniteElementShaft(c, elements=16, modes=12),
                                  lambda c: FlexibleLinear(c, 5)])
def test_pair_near_18_agrees_with_the_beam_under_its_law(beam_machine, make):
    """Under the beam's law (a prescribed load torque) the reduced models
    with the tilt-spin coupling give the beam's halves of the pair near nu_n = 18.4 within
    0.001 per revolution (measured 2e-4); under the paper's law (the load absorbs the spin)
    the pair is as with a straight joint, flutter and all."""
    r = multipliers(make(beam_machine), NU, GAMMA)
    got = _pair(r, 17.0, 19.5)
    assert len(got) == 2
    assert np.max(np.abs(got - np.array(BEAM_PAIR_4))) < 1e-3, got
    paper = _pair(multipliers(make(beam_machine.with_idealization(load_law="driving-torque")),
                              NU, GAMMA), 17.0, 19.5)
    straight = _pair(multipliers(make(beam_machine.replace(alpha0=0.0, delta0=0.0)), NU, GAMMA),
                     17.0, 19.5)
    assert paper[0] > 0 and np.allclose(paper, straight, atol=2e-5)


def test_straight_joint_changes_nothing(lab):
    """A straight joint has no tilt-spin coupling: every law gives the same coefficients."""
    c = lab.replace(alpha0=0.0, delta0=0.0)
    ref = FiniteElementShaft(c.with_idealization(load_law="driving-torque"), elements=8,
                             modes=8).coefficients(0.08, GAMMA)
    for law in ("nominal-power", "constant"):
        for tor in ("rigid", "elastic"):
            m = FiniteElementShaft(c.with_idealization(load_law=law, torsion=tor), elements=8,
                                   modes=8)
            pc = m.coefficients(0.08, GAMMA)
            assert m.n_dof == 8 and np.array_equal(pc.M, ref.M) and np.array_equal(pc.K0, ref.K0)


def test_rigid_model_takes_the_quasi_static_spin(lab):
    """eq 21 under a prescribed load torque: the root inertia Jz <c c^T> in its (gamma, beta)
    coordinates (u0' = beta, v0' = -gamma), tiny beside J (eta tan^2 chi)."""
    c = lab.with_idealization(load_law="constant")
    dM = RigidLinear(c).coefficients(1.0, 0.0).M - np.eye(2)
    R = tilt_spin_mean(lab.alpha0, lab.delta0)
    B = np.array([[0.0, 1.0], [-1.0, 0.0]])
    assert np.allclose(dM, lab.eta * B.T @ R @ B, rtol=1e-8, atol=0)  # M - I: round-off 1e-16


def test_the_averaged_coupling_states_where_it_does_not_apply():
    """The linear models average the tilt-spin coupling over a turn; a lateral pair within
    4 nu of a torsion mode is outside that (the rod's response changes over the band the
    harmonics carry it to). The tube example's torsion mode (fixed-free rod, sqrt(G / rho)
    pi / 2 l: nu_n 5.66) sits 0.63 above its second bending pair: flagged at nu = 0.45;
    the bearing and first bending pairs are not; a straight joint or the paper's absorbing
    law never is."""
    from ujoint.cases import load_case

    tube = load_case("examples/tube.toml")
    spin = RootSpin(tube)
    closed = math.pi / 2 * math.sqrt(tube.shear_modulus / tube.density) / tube.length / tube.omega0
    assert spin.torsion_nu()[0] == pytest.approx(closed, rel=1e-12)
    assert spin.averaging_problem(0.45, 5.05) and "5.657" in spin.averaging_problem(0.45, 5.05)
    assert spin.averaging_problem(0.45, 1.7) is None and spin.averaging_problem(0.45, 0.52) is None
    assert spin.averaging_problem(0.1, 5.05) is None  # 4 nu = 0.4 < 0.61
    straight = RootSpin(tube.replace(alpha0=0.0, delta0=0.0))
    assert straight.averaging_problem(0.45, 5.05) is None
    absorbing = RootSpin(tube.with_idealization(load_law="driving-torque"))
    assert absorbing.averaging_problem(0.45, 5.05) is None
