"""The intermediate shaft bending between two joints (reduced_models/driveline_lateral.py)
against references outside it: the paper's joint moment (eqs 26-27) at the first end, the
statics of a massless cross at the second, the pinned Rayleigh beam's frequencies, and the
conservativeness of a torque passed through two Hooke joints."""

import math

import numpy as np
import pytest
from chains import HEAD, PINION, RANGE, TUBE, joint, shaft, two_joints

from reduced_models.driveline_lateral import DrivelineLateral, _harmonics, end_law
from reduced_models.frequencies import natural_frequencies
from reduced_models.stability import zones
from ujoint import models
from ujoint.driveline_case import load_driveline, parse_driveline
from ujoint.errors import InputError

TAU = np.linspace(0.0, 2.0 * math.pi, 64, endpoint=False)


def test_the_first_end_is_the_papers_joint_moment():
    """At z = 0 the law is eqs 26-27 with the follower part of the axial torque (fe.py's
    ``root="hooke"``): per unit T0, on (u0', v0'), the driving arm at (cos tau, sin tau) and
    the driving axis K = (-a0, d0, 1): mean stiffness [[0, -1/2], [1/2, 0]] (the paper's
    [[0, 1], [-1, 0]] / 2 plus the follower [[0, -1], [1, 0]]), sin 2tau [[1, 0], [0, -1]] / 2,
    cos 2tau [[0, -1], [-1, 0]] / 2; forcing (d0, a0) / 2, sin 2tau (-a0, -d0) / 2, cos 2tau
    (-d0, a0) / 2."""
    a0, d0 = 0.03, -0.02
    e = np.column_stack([np.cos(TAU), np.sin(TAU)])
    K, f, _, _ = end_law(1.0, e, np.array([-a0, d0]))
    k0, kc, ks = _harmonics(K, TAU)
    f0, fc, fs = _harmonics(f, TAU)
    np.testing.assert_allclose(k0, [[0.0, -0.5], [0.5, 0.0]], atol=1e-14)
    np.testing.assert_allclose(ks, [[0.5, 0.0], [0.0, -0.5]], atol=1e-14)
    np.testing.assert_allclose(kc, [[0.0, -0.5], [-0.5, 0.0]], atol=1e-14)
    np.testing.assert_allclose(f0, [0.5 * d0, 0.5 * a0], atol=1e-14)
    np.testing.assert_allclose(fs, [-0.5 * a0, -0.5 * d0], atol=1e-14)
    np.testing.assert_allclose(fc, [-0.5 * d0, 0.5 * a0], atol=1e-14)


def _cross_moment_on_input(t, e_out, b):
    """The moment a massless cross on ideal revolute joints exerts on its input shaft (end
    tangent ``t``) when it delivers the unit torque about the output's axis ``e_out``, the
    output's arm ``b``: the input's arm a is square to t and b; the cross passes no moment
    along either arm, so the moment lies along a x b; its output-axial part is the torque."""
    a = np.cross(t, b)
    a /= np.linalg.norm(a)
    n = np.cross(a, b)
    return -n / (n @ e_out)


@pytest.mark.parametrize("psi", [0.3, 1.1, 2.5])
def test_the_second_end_is_the_statics_of_the_cross(psi):
    """At z = l the shaft drives the joint (sigma = -1): the law's lateral moment matches the
    cross's exact statics to first order in the slope and the tilt (the error falls as
    their square)."""
    errs = []
    for eps in (1e-3, 1e-4):
        s, c = eps * np.array([0.7, -0.4]), eps * np.array([-0.5, 0.9])
        e_out = np.array([c[0], c[1], 1.0])
        e_out /= np.linalg.norm(e_out)
        b = np.array([math.cos(psi), math.sin(psi), 0.0])
        b -= (b @ e_out) * e_out
        b /= np.linalg.norm(b)
        t = np.array([s[0], s[1], 1.0])
        t /= np.linalg.norm(t)
        P = _cross_moment_on_input(t, e_out, b)[:2]
        e = b[:2] / np.linalg.norm(b[:2])
        J = np.array([[0.0, 1.0], [-1.0, 0.0]])
        K, f, _, _ = end_law(-1.0, e[None], c)
        # the law's moment P from its weak-form parts: -J P = K s - f
        P_law = J @ (K[0] @ s - f[0])
        errs.append(np.abs(P - P_law).max() / eps)
    assert errs[1] < 1e-3 and errs[1] < 0.2 * errs[0]


def test_a_torque_through_two_joints_is_conservative():
    """Torque passed through two Hooke joints is conservative: the stiffness of the coupled
    model is symmetric at every tau, under the load's torque, in Z, W and with a phase error."""
    for name in ("propshaft-z", "propshaft-w", "propshaft-phase-error"):
        d = load_driveline(name)
        pc = DrivelineLateral(d).coefficients(0.5, 3.0 * d.gamma_max)
        for tau in np.linspace(0.0, math.pi, 9):
            K = pc.at(tau)[1]
            assert np.abs(K - K.T).max() < 1e-12 * np.abs(K).max()
        assert np.abs(pc.Kc[:3, 3:]).max() > 1e-4  # and the couplings are there


def test_straight_joints_bend_as_the_pinned_rayleigh_beam():
    """Straight joints uncouple the bending: the pinned-pinned Rayleigh beam,
    nu_k = k^2 / sqrt(1 + (k pi)^2 I / (A l^2)) in units of the Euler-Bernoulli first
    critical, to 1e-7 (64 elements; the Hermite cubics converge from above as h^4: the
    second mode 1.6e-5 high at 16, the default 8 puts the first 1.6e-5 high); the torsion is
    driveline-torsion's."""
    d = two_joints(0.0, 0.0)
    m = DrivelineLateral(d, elements=64, modes=4)
    s = d.shafts[0]
    r2 = s.area_moment / s.area / s.length ** 2
    nu_n = np.sort(natural_frequencies(m).nu_n)
    tors = natural_frequencies(models.make("driveline-torsion", d)).nu_n
    bend = [k ** 2 / math.sqrt(1.0 + (k * math.pi) ** 2 * r2) for k in (1, 1, 2, 2)]
    np.testing.assert_allclose(np.sort(np.concatenate([bend, tors])), nu_n, rtol=1e-7)


def test_the_combination_zone_of_the_whirl_and_the_coupling_mode():
    """The propeller shaft's lateral-torsional combination zone at 2 Omega = omega_whirl +
    omega_torsion (the chain on its coupling and the tube's first bending): found, named,
    within its own width of (nu_t + nu_w) / 2, and there without torque (the torque's
    fluctuation through the bent joints, not its mean, couples them)."""
    d = load_driveline("propshaft-z")
    m = DrivelineLateral(d)
    nu_n = natural_frequencies(m).nu_n
    for gamma in (0.0, d.gamma_max):
        z = zones(m, gamma, 0.57, 0.61, n_scan=41).intervals
        assert [iv.label for iv in z] == ["(nu1+nu3)/2"]
        width = z[0].nu_hi - z[0].nu_lo
        assert 1e-4 < width < 1e-2
        assert abs(z[0].centre - (nu_n[0] + nu_n[2]) / 2) < width


def test_bad_options_and_a_driveline_with_nothing_to_bend():
    d = load_driveline("propshaft-z")
    with pytest.raises(InputError, match="elements"):
        DrivelineLateral(d, elements=1)
    with pytest.raises(InputError, match="modes = 40 exceeds"):
        DrivelineLateral(d, elements=4, modes=40)
    one = parse_driveline(HEAD + joint(3.0) + shaft("s", 0.6, 0.02, 0.0, "rigid")
                          + '[load]\nkind = "inertia"\ninertia = 0.1\n' + RANGE,
                          "one.toml")
    with pytest.raises(InputError, match="one.toml: model driveline-lateral: no shaft is held"):
        DrivelineLateral(one)
    assert TUBE and PINION  # the shared texts the two-joint helper builds on


def test_the_square_of_the_coupling_has_its_four_tau_part():
    """``_square`` against the product g(tau) g(tau)^T sampled directly, g = g0 + gc cos 2tau
    + gs sin 2tau: the 4 tau harmonic is a part of it (dropped, the joint spring's energy was
    no square and the relief below failed)."""
    from reduced_models.driveline_lateral import _square

    rng = np.random.default_rng(3)
    g0, gc, gs = rng.normal(size=(3, 4))
    parts = _square(g0, gc, gs)
    for t in (0.0, 0.37, 1.9, 2.6):
        g = g0 + gc * math.cos(2 * t) + gs * math.sin(2 * t)
        rebuilt = (parts[0] + parts[1] * math.cos(2 * t) + parts[2] * math.sin(2 * t)
                   + parts[3] * math.cos(4 * t) + parts[4] * math.sin(4 * t))
        np.testing.assert_allclose(rebuilt, np.outer(g, g), atol=1e-13)


@pytest.mark.parametrize("segments", [1, 4])
def test_a_twist_at_a_joint_costs_nothing_when_the_chain_can_follow(segments):
    """The end slope turns the joint's output (g = x_p + G . s); with the load free (an
    inertia) the chain beyond can turn with it at no cost, so at any frozen tau and no
    torque, the stiffness condensed statically onto the bending is the bare shaft's. Reference:
    that statement. With the 4 tau part of k G G^T dropped the condensed stiffness stayed
    2.5e-4 above the shaft's at 4 torsion elements a shaft, growing with the elements (6e-5
    at 1, 1e-3 at 16: k grows with them); kept, 5e-6 is left (the speed ratio taken as 1 in
    the coupling, O(beta^2) of it)."""
    m = DrivelineLateral(load_driveline("propshaft-z"), segments=segments)
    pc = m.coefficients(1.0, 0.0)
    nt = m.torsion.n_dof
    t, b = slice(0, nt), slice(nt, None)
    Kb = m.spans[0].Kb
    for tau in (0.0, 0.3, 1.1):
        _, K, _ = pc.at(tau)
        Kc = K[b, b] - K[b, t] @ np.linalg.solve(K[t, t], K[t, b])
        assert np.abs(Kc - Kb).max() <= 2e-5 * np.abs(Kb).max()
