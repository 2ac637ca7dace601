"""Driveline torsion in the reduced family (reduced_models/torsion.py) against references
outside it: the Hooke joint's speed-ratio series, Mathieu's equation (scipy.special), the
fixed-mass rod's frequency equation, and an exact non-linear one-degree-of-freedom chain
integrated here with its own Floquet multipliers."""

import math

import numpy as np
import pytest
from chains import HEAD, RANGE, joint, rig, shaft, two_joints
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, fsolve
from scipy.special import mathieu_a, mathieu_b

from reduced_models.frequencies import natural_frequencies
from reduced_models.stability import zones
from reduced_models.torsion import TorsionLinear, joint_harmonics
from ujoint import models
from ujoint.driveline import Chain, Joint
from ujoint.driveline_case import load_driveline, parse_driveline
from ujoint.errors import CaseError, InputError


@pytest.mark.parametrize("deg", [1.0, 5.0, 20.0, 40.0])
def test_a_joints_harmonic_is_the_speed_ratio_series(deg):
    """omega2 / omega1 = cos b / (1 - sin^2 b cos^2 theta) = 1 + 2 sum q^n cos 2n theta with
    q = tan^2(b / 2): the 2 tau harmonic of one joint has the modulus 2 q, at any angle."""
    R = joint_harmonics(Chain([Joint.from_degrees(deg)]))
    assert abs(R[0]) == pytest.approx(2.0 * math.tan(math.radians(deg) / 2.0) ** 2, rel=1e-12)


def test_a_z_arrangement_cancels_at_the_output_but_the_tube_still_oscillates():
    R = joint_harmonics(load_driveline("propshaft-z").chain())
    assert abs(R[0]) > 1e-3
    # the output's ratio r1 r2 is 1 exactly, so r2 = 1 / r1: its 2 tau harmonic is -R1 up
    # to the O(R^3) that the square of r1's 4 tau harmonic brings down
    assert abs(R[0] + R[1]) < abs(R[0]) ** 3
    pc = TorsionLinear(load_driveline("propshaft-z")).coefficients(0.5, 0.0)
    assert np.hypot(pc.fc, pc.fs).max() > 0  # the tube's own uneven turning forces it


@pytest.mark.parametrize("order", [1, 2])
def test_the_zones_of_a_stiffness_modulated_node_are_mathieus(order):
    """One free node (the tube's far end) between the first joint's prescribed output and,
    through a 10 deg joint, a constant-speed load: J y'' + (k1 + k2 g'^2) y = 0 with g'^2 = 1
    + 4 tan^2(5 deg) cos 2 tau, Mathieu's equation with a = (k1 + k2) / J Omega^2 and |q| =
    2 tan^2(5 deg) k2 / J Omega^2. Its zone of order n lies between a = a_n(|q|) and
    b_n(|q|) (scipy.special.mathieu_a, mathieu_b); matched to 1e-6 in speed."""
    d = two_joints(3.0, 10.0)
    m = TorsionLinear(d)
    t, p = d.shafts
    unit = t.polar_inertia * d.omega0 ** 2
    A = (t.torsional_spring + p.torsional_spring) / unit
    Q = 2.0 * math.tan(math.radians(5.0)) ** 2 * p.torsional_spring / unit
    c = math.sqrt(A) / order
    ref = sorted(brentq(lambda nu: A / nu ** 2 - f(order, Q / nu ** 2), 0.9 * c, 1.1 * c,
                        xtol=1e-14) for f in (mathieu_a, mathieu_b))
    span = 0.03 if order == 1 else 0.005
    z = zones(m, 0.0, (1 - span) * c, (1 + span) * c, n_scan=201)
    assert len(z.intervals) == 1
    zi = z.intervals[0]
    assert zi.nu_lo == pytest.approx(ref[0], rel=1e-6)
    assert zi.nu_hi == pytest.approx(ref[1], rel=1e-6)
    assert zi.label == f"nu1/{order}"


def test_the_segments_converge_to_the_fixed_mass_rods_frequency():
    """A rod held at one end (the straight joint's output, turning at the source's speed)
    with an inertia J_L at the other: omega l / c tan(omega l / c) = I_rod / J_L (a textbook
    frequency equation, c = sqrt(G / rho)). The lumped chain converges to it, first order in
    the element length (the massless output yoke's share moves one node on)."""
    jl = 0.004
    d = parse_driveline(HEAD + joint(0.0) + shaft("rod", 1.4, 0.0381, 0.0360, "rigid")
                        + f'[load]\nkind = "inertia"\ninertia = {jl}\n' + RANGE)
    s = d.shafts[0]
    ratio = s.polar_inertia / jl
    x = brentq(lambda x: x * math.tan(x) - ratio, 1e-9, math.pi / 2 - 1e-12)
    g = s.youngs_modulus / (2.0 * (1.0 + s.poisson_ratio))
    exact = x * math.sqrt(g / s.density) / s.length / d.omega0
    err = [abs(natural_frequencies(TorsionLinear(d, segments=n)).nu_n[0] / exact - 1.0)
           for n in (4, 8, 16, 32)]
    assert err[-1] < 2e-3
    assert all(b < 0.6 * a for a, b in zip(err, err[1:]))  # converging, about halving


def _exact_chain_edges(d, T0, lo, hi):
    trace = _exact_chain(d, T0)[0]
    return [brentq(trace, a, b, xtol=1e-12) for a, b in ((lo[0], lo[1]), (hi[0], hi[1]))]


def _exact_chain_radius(d, T0, nu):
    return _exact_chain(d, T0)[1](nu)


def _exact_chain(d, T0):
    """(trace - 2, spectral radius) as functions of nu for the exact one-node chain (the
    Mathieu test's, the first joint straight):
    J x'' = -k1 (x - Omega t) + k2 (L - g(x)) g'(x), g(x) = atan2(sin x, cos b cos x) the
    Hooke joint's output, L = Omega t - T0 (1/k1 + 1/k2) the constant-speed load; Floquet
    multipliers of its periodic orbit (period pi / Omega) from the variational equation,
    the edges where |trace| = 2 (one degree of freedom, no damping: det = 1)."""
    t, p = d.shafts
    k1, k2, J = t.torsional_spring, p.torsional_spring, t.polar_inertia
    cb = math.cos(d.joints[1].angle)

    def g(x):
        # atan2(sin x, cos b cos x) on the branch of x (its difference from x, bounded)
        return x + math.atan2(math.sin(x) * math.cos(x) * (1 - cb),
                              cb * math.cos(x) ** 2 + math.sin(x) ** 2)

    def dg(x):
        return cb / (1.0 - (1.0 - cb * cb) * math.cos(x) ** 2)

    def d2g(x):
        den = 1.0 - (1.0 - cb * cb) * math.cos(x) ** 2
        return -cb * (1.0 - cb * cb) * math.sin(2 * x) / den ** 2

    def monodromy(nu):
        W = nu * d.omega0
        lag = T0 * (1 / k1 + 1 / k2)

        def rhs(t_, z):
            x, v, a, b, c, e = z
            L = W * t_ - lag
            acc = (-k1 * (x - W * t_) + k2 * (L - g(x)) * dg(x)) / J
            kx = (k1 + k2 * (dg(x) ** 2 - (L - g(x)) * d2g(x))) / J
            return [v, acc, c, e, -kx * a, -kx * b]

        period = math.pi / W

        def flow(z0):
            return solve_ivp(rhs, (0, period), [*z0, 1, 0, 0, 1], rtol=1e-12, atol=1e-14,
                             method="DOP853").y[:, -1]

        def miss(z0):
            end = flow(z0)
            return [end[0] - z0[0] - math.pi, end[1] - z0[1]]

        z0 = fsolve(miss, [-T0 / k1, W], xtol=1e-13)
        return flow(z0)

    def trace(nu):
        end = monodromy(nu)
        return abs(end[2] + end[5]) - 2.0

    def radius(nu):
        end = monodromy(nu)
        return float(np.max(np.abs(np.linalg.eigvals(end[2:].reshape(2, 2)))))

    return trace, radius


@pytest.mark.parametrize("twist", [0.0, 0.02])
def test_the_linear_zone_matches_the_exact_chains_with_torque(twist):
    """At a 3 deg joint the model's principal zone matches the exact chain's (own ODE,
    own Floquet) to O(beta^4): edges to 2e-5, width to 1 %, with and without a mean
    torque (twist 0.02 rad in the load's shaft): a single node's torque term stands in
    quadrature with the stiffness modulation, so the torque changes the zone only at
    second order in the twist, in both."""
    d = two_joints(0.0, 3.0)
    p = d.shafts[1]
    T0 = twist * p.torsional_spring
    m = TorsionLinear(d)
    gamma = d.gamma_from_torque(T0)
    c = natural_frequencies(m).nu_n[0]
    z = zones(m, gamma, 0.995 * c, 1.005 * c, n_scan=201).intervals
    assert len(z) == 1
    lo, hi = z[0].nu_lo, z[0].nu_hi
    w = hi - lo
    ex = _exact_chain_edges(d, T0, (lo - 0.2 * w, lo + 0.2 * w), (hi - 0.2 * w, hi + 0.2 * w))
    assert lo == pytest.approx(ex[0], rel=2e-5)
    assert hi == pytest.approx(ex[1], rel=2e-5)
    assert w == pytest.approx(ex[1] - ex[0], rel=1e-2)


def test_the_row_is_a_driveline_model_and_refuses_what_it_cannot_model(lab):
    spec = models.get(models.TORSION)
    assert spec.machine == models.DRIVELINE
    assert models.TORSION not in models.names()  # the single-joint consumers' list
    assert models.TORSION in models.names("zones", machine=None)
    with pytest.raises(InputError, match="needs a driveline"):
        models.make(models.TORSION, lab)
    d = load_driveline("propshaft-z")
    for bad in (0, 1.5, True, 500):
        with pytest.raises(InputError, match="segments"):
            TorsionLinear(d, segments=bad)
    nodof = parse_driveline(HEAD + joint(3.0) + shaft("rod", 1.0, 0.02, 0.0, "rigid") + RANGE)
    with pytest.raises(InputError, match="no torsional degree of freedom"):
        TorsionLinear(nodof)
    assert TorsionLinear(nodof, segments=2).n_dof == 1


@pytest.mark.parametrize("table, field", [
    ("[driver]\ninertia = 0.1\n", "driver.stiffness"),
    ("[driver]\nstiffness = 1e4\n", "driver.inertia"),
    ("[driver]\nstiffness = -1.0\ninertia = 0.1\n", "driver.stiffness"),
    ("[driver]\nstiffness = 1e4\ninertia = 0.1\nspeed = 3\n", "driver.speed"),
    ('[load]\nkind = "brake"\n', "load.kind"),
    ('[load]\nkind = "inertia"\n', "load.inertia"),
    ("[load]\ndamping = 2.0\n", "load.kind"),
    ('[load]\nkind = "inertia"\ninertia = 1.0\ndamping = -1.0\n', "load.damping"),
    ('[load]\ntorque = "big"\n', "load.torque"),
])
def test_a_bad_driver_or_load_is_named(table, field):
    with pytest.raises(CaseError, match=f"field '{field}'"):
        two_joints(3.0, 3.0, table)


def test_a_driver_on_a_coupling_and_an_inertia_load_are_nodes():
    d = two_joints(3.0, 3.0, "[driver]\nstiffness = 2e4\ninertia = 0.05\ndamping = 3.0\n"
                   '[load]\nkind = "inertia"\ninertia = 2.0\ntorque = 200.0\ndamping = 5.0\n')
    m = TorsionLinear(d, segments=2)
    assert m.dof_names == ("driver", "tube.1", "tube.2", "pinion.1", "pinion.2")
    M, C, K = m.constant_physical(1.0, 0.0)
    assert M[0, 0] * d.J == pytest.approx(0.05)
    assert M[-1, -1] * d.J == pytest.approx(2.0 + d.shafts[1].polar_inertia / 4)
    # the stiffness at rest is the chain's springs in series, symmetric and positive
    assert np.allclose(K, K.T) and np.all(np.linalg.eigvalsh(K) > 0)
    assert C[0, 0] > 0 and C[-1, -1] > 0


# ---- the exact chain (reduced_models/torsion_exact.py) ------------------------------------
@pytest.mark.parametrize("name", ["propshaft-z", "propshaft-w", "propshaft-phase-error", "rig"])
def test_the_exact_joints_and_nominal_motion_are_the_chains(name):
    """The closed-form joints (phase and offset taken once) reproduce the vector
    construction of ujoint.driveline.Chain at every angle: each joint's output angle and speed
    ratio, and the series of each shaft's nominal motion, to 1e-12."""
    from reduced_models.torsion_exact import TorsionExact

    d = rig(10.0) if name == "rig" else load_driveline(name)
    e = TorsionExact(d)
    t = np.linspace(0.0, 2.0 * math.pi, 97)
    k = d.chain().kinematics(t)
    for j in range(1, len(d.joints) + 1):
        g, dg, _ = e.joint(j, k.angle[j - 1])
        assert np.max(np.abs(g - k.angle[j])) < 1e-12
        assert np.max(np.abs(dg - k.speed[j] / k.speed[j - 1])) < 1e-12
    for s in range(len(d.joints) + 1):
        a, w, _ = e.nominal(s, t)
        assert np.max(np.abs(a - k.angle[s])) < 1e-12 and np.max(np.abs(w - k.speed[s])) < 1e-12


def test_the_exact_chain_model_matches_the_exact_chain_written_here():
    """Two exact implementations of the one-node chain (this file's and the model's) agree
    inside the principal zone at 3 deg with torque: the spectral radius to 1e-7."""
    from reduced_models.torsion_exact import TorsionExact, multipliers

    d = two_joints(0.0, 3.0)
    m = TorsionLinear(d)
    c = natural_frequencies(m).nu_n[0]
    T0 = 0.02 * d.shafts[1].torsional_spring
    zi = zones(m, d.gamma_from_torque(T0), 0.995 * c, 1.005 * c, n_scan=201).intervals[0]
    r = multipliers(TorsionExact(d), zi.centre, d.gamma_from_torque(T0))
    ref = _exact_chain_radius(d, T0, zi.centre)
    assert r.spectral_radius > 1.0002
    assert r.spectral_radius == pytest.approx(ref, abs=1e-7)


def test_where_the_linear_model_misplaces_a_zone_the_exact_and_multibody_chains_agree():
    """The rig at 10 deg: the first mode (the whole chain on its soft coupling; the shafts
    20 and 70 times stiffer) has a principal zone whose width is of order R J_tube / J, while
    the linear model's dropped O(k_shaft R^2) shifts that mode by more: the linear model puts
    the zone 0.5 % low (at nu = 0.17957) and is stable at 0.1805, where the exact chain
    (shooting about its steady motion) and the Exudyn chain are both unstable and agree on
    the spectral radius to 5e-5 (measured 1.000549 and 1.000535). The second mode's zone
    agrees in all three (the test above)."""
    from multibody.driveline import ExudynTorsion, period_map
    from reduced_models.stability import floquet
    from reduced_models.torsion_exact import TorsionExact, multipliers

    d = rig(10.0)
    g = d.gamma_max
    lin = TorsionLinear(d)
    assert floquet(lin, 0.17957, g).spectral_radius[0] > 1.0005
    assert floquet(lin, 0.1805, g).spectral_radius[0] < 1.0 + 1e-9
    ex = multipliers(TorsionExact(d), 0.1805, g).spectral_radius
    mb = period_map(ExudynTorsion(d), 0.1805, g).spectral_radius
    assert ex > 1.0004 and mb > 1.0004
    assert mb == pytest.approx(ex, abs=5e-5)


# ---- the command line ------------------------------------------------------------------
def test_the_driveline_models_run_from_the_command_line():
    """frequencies, zones and floquet take a driveline with a driveline model; the zone the
    command prints is the one the Python call finds, and the multibody chain's multipliers
    come through in the same JSON shape."""
    import json

    from cli_inprocess import run_cli

    d = load_driveline("propshaft-z")
    for seg in (None, 4):
        extra = () if seg is None else ("--segments", str(seg))
        code, out, err = run_cli("frequencies", "--case", "propshaft-z", "--model",
                                 "driveline-torsion", *extra, "--json")
        assert code == 0, err
        doc = json.loads(out)
        ref = natural_frequencies(TorsionLinear(d, segments=seg or 1)).nu_n
        assert doc["nu_n"] == pytest.approx(ref.tolist(), rel=1e-12)
        assert set(doc["whirl"]) == {"torsional"}
    m = TorsionLinear(d)
    g = d.gamma_max
    code, out, err = run_cli("zones", "--case", "propshaft-z", "--model", "driveline-torsion",
                             "--nu", "1.98:2.05", "--gamma", f"{g!r}", "--json")
    assert code == 0, err
    iv = json.loads(out)["intervals"]
    ref = zones(m, g, 1.98, 2.05, n_scan=2001).intervals
    assert len(iv) == len(ref) == 1
    assert iv[0]["nu_lo"] == pytest.approx(ref[0].nu_lo, rel=1e-9)
    code, out, err = run_cli("floquet", "--case", "propshaft-z", "--model",
                             "exudyn-driveline-torsion", "--nu", f"{ref[0].centre!r}",
                             "--gamma", f"{g!r}", "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["model"] == "exudyn-driveline-torsion" and len(doc["multipliers"]) == 6
    assert doc["spectral_radius"] > 1.0005
    assert doc["provenance"]["case_digest"] == d.digest


@pytest.mark.parametrize("argv, says", [
    (("frequencies", "--case", "propshaft-z"), "the single-joint models do not take one"),
    (("frequencies", "--case", "lab", "--model", "driveline-torsion"),
     "'lab' is a single-joint case"),
    (("frequencies", "--case", "propshaft-z", "--model", "driveline-torsion", "--joint-deg",
      "1,1"), "--joint-deg changes a single-joint case"),
    (("floquet", "--case", "propshaft-z", "--model", "driveline-torsion-exact", "--nu", "1",
      "--gamma", "0", "--method", "hill"), "--method hill applies to"),
    (("frequencies", "--case", "lab", "--model", "rigid", "--segments", "4"),
     "--segments applies to driveline-torsion, driveline-lateral only"),
])
def test_the_command_line_refuses_a_driveline_mixed_with_a_joint_in_one_line(argv, says):
    from cli_inprocess import run_cli

    code, out, err = run_cli(*argv)
    assert code == 2 and says in err and err.count("\n") == 1, err


def test_the_linear_models_validity_says_which_zones_it_places():
    """The dropped O(k R^2) estimate against the linear model's own displacement of the
    coupling mode's zone (its second-order effects, which the exact chain's dropped terms
    cancel: the exact chain's zone contains nu_n, the test above): within 20 % on the rig at
    10 deg, that mode flagged and the stiff modes placed; the Mathieu node placed."""
    from reduced_models.torsion import mode_validity, validity

    d = rig(10.0)
    m = TorsionLinear(d)
    rows = mode_validity(m, d.gamma_max)
    assert [r["placed"] for r in rows] == [False, True, True]
    nu1 = rows[0]["nu_n"]
    z = zones(m, d.gamma_max, 0.99 * nu1, 1.0 * nu1, n_scan=501).intervals
    assert len(z) == 1
    moved = 1.0 - z[0].centre / nu1
    assert rows[0]["dropped_shift"] == pytest.approx(moved, rel=0.2)
    d_, line = validity(m)
    assert not d_["valid"] and "driveline-torsion-exact" in line
    assert validity(TorsionLinear(two_joints(3.0, 10.0)))[0]["valid"]


def _absolute_chain_multipliers(d, nu, gamma, h=1e-5):
    """A third implementation of a three-node chain (driver yoke on its coupling, a shaft
    between two joints, a load inertia taking the torque), written here in absolute angles:
    J_i theta_i'' from the springs and the joints' exact functions g_j, each g_j(theta) -
    theta (periodic in pi) as a Fourier series of the vector construction
    (ujoint.driveline.Chain: the second joint's input by Newton), its own shooting for the
    periodic motion theta_i(t + pi / Omega) = theta_i(t) + pi and its own monodromy (central
    differences). Nothing here is torsion_exact's: not its closed-form joint, its nominal
    series, its deviations or its shooting."""
    from ujoint.driveline_torsion import lumped_torsion

    ch = lumped_torsion(d, 1)
    assert [(p, q, j) for p, q, _, j, _ in ch.springs] == [(None, 0, None), (0, 1, 1), (1, 2, 2)]
    Jn = ch.inertia
    kc, kt, kp = (s[2] for s in ch.springs)
    chain, T0 = d.chain(), d.torque(gamma)
    M = 1024
    th = np.arange(M) * math.pi / M
    h1 = chain.kinematics(th).angle[1] - th
    tau = th.copy()
    for _ in range(40):
        k = chain.kinematics(tau)
        tau -= (k.angle[1] - th) / k.speed[1]
    h2 = chain.kinematics(tau).angle[2] - th
    n = np.arange(60)

    def series(h):
        c = np.fft.rfft(h)[:60] / M

        def g(x):
            e = np.exp(2j * n * x)
            return x + 2.0 * (e @ c).real - c[0].real, 1.0 + 2.0 * (e @ (2j * n * c)).real
        return g

    g1, g2 = series(h1), series(h2)
    Om = nu * d.omega0
    T = math.pi / Om

    def f(t, z):
        a = z[:3] + Om * t
        a1, d1 = g1(a[0])
        a2, d2 = g2(a[1])
        s1, s2 = kt * (a[1] - a1), kp * (a[2] - a2)
        acc = [(-kc * (a[0] - Om * t) + s1 * d1) / Jn[0], (-s1 + s2 * d2) / Jn[1], (-s2 - T0) / Jn[2]]
        return np.concatenate([z[3:], acc])

    def P(z0):
        z = solve_ivp(f, (0.0, T), z0, method="DOP853", rtol=1e-11, atol=1e-13).y[:, -1].copy()
        z[:3] -= math.pi - Om * T
        return z

    z = np.zeros(6)
    z[0] = -T0 / kc
    z[1] = g1(z[0])[0] - T0 / kt
    z[2] = g2(z[1])[0] - T0 / kp
    hs = np.array([h] * 3 + [h * Om] * 3)
    for _ in range(8):
        pz = P(z)
        jac = np.column_stack([(P(z + e) - P(z - e)) / (2 * e.sum()) for e in np.diag(hs)])
        if np.linalg.norm((pz - z) / hs) < 1e-3:
            return np.linalg.eigvals(jac)
        z = z + np.linalg.solve(np.eye(6) - jac, pz - z)
    raise AssertionError("no periodic motion")


def test_the_exact_chain_is_a_third_implementations_on_the_z_propeller_shaft():
    """The Z propeller shaft on its rig under its 100 N m, inside the principal zone of its
    first mode (the whole chain on the coupling, the two joints' modulation cancelling but
    for the tube's inertia and the torque's wind-up): driveline-torsion-exact's multipliers
    against the absolute-angle chain written above, every modulus to 1e-7, both maps from
    perturbations of 1e-5 (at 1e-6 the integration's tolerance leaves 2e-7 of noise on the
    moduli of the pairs off the zone, in both implementations). This decided
    between the exact and the Exudyn chain where their zones there differed by 5 % in width
    (the Exudyn chain's crosses started at the untwisted kinematics; the test below)."""
    from reduced_models.torsion_exact import TorsionExact, multipliers

    d = load_driveline("propshaft-z")
    g, nu = d.gamma_max, 0.180495591
    ours = np.sort(np.abs(multipliers(TorsionExact(d), nu, g).multipliers))
    ref = np.sort(np.abs(_absolute_chain_multipliers(d, nu, g)))
    assert ref[-1] > 1.00004
    assert ours == pytest.approx(ref, abs=1e-7)


@pytest.mark.parametrize("name", ["propshaft-z", "propshaft-w"])
def test_off_the_zones_the_exact_chains_multipliers_are_on_the_unit_circle(name):
    """An undamped chain is Hamiltonian, so off every zone its multipliers lie on the unit
    circle: driveline-torsion-exact's, at a quarter and three quarters of the top speed
    under the driveline's torque (the flutter check's points), to 2e-8 (shooting's
    perturbation of 1e-6 left them up to 2e-7 off: integration noise)."""
    from reduced_models.torsion_exact import TorsionExact, multipliers

    d = load_driveline(name)
    m = TorsionExact(d)
    for rpm in (1250.0, 3750.0):
        w = multipliers(m, rpm * math.pi / 30.0 / d.omega0, d.gamma_max).multipliers
        assert np.max(np.abs(np.abs(w) - 1.0)) < 2e-8
