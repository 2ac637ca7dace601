"""Driveline torsion in the reduced family (reduced_models/torsion.py) against references
outside it: the Hooke joint's speed-ratio series, Mathieu's equation (scipy.special), the
fixed-mass rod's frequency equation, and an exact non-linear one-degree-of-freedom chain
integrated here with its own Floquet multipliers."""

import math

import numpy as np
import pytest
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

HEAD = 'name = "t"\ndescription = "torsion test"\n'
RANGE = "[operating_range]\nrpm_max = 5000.0\n"


def shaft(name, length, ro, ri, support=None):
    s = (f'[[shaft]]\nname = "{name}"\nlength = {length}\nyoungs_modulus = 2.07e11\n'
         f"density = 7850.0\nouter_radius = {ro}\ninner_radius = {ri}\n")
    return s + (f'support = "{support}"\n' if support else "")


def joint(deg, plane=0.0):
    return f"[[joint]]\nangle_deg = {deg}\nplane_deg = {plane}\n"


TUBE = shaft("tube", 1.4, 0.0381, 0.0360)
PINION = shaft("pinion", 0.6, 0.02, 0.0, "rigid")


def two_joints(b1, b2, extra=""):
    return parse_driveline(HEAD + joint(b1) + TUBE + joint(b2, 180.0) + PINION + extra + RANGE)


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


# ---- the multibody chain (multibody/driveline.py) against the reduced model ---------------
def _rig(deg):
    """The built-in Z propeller shaft on its rig (a motor on a coupling of 2000 N m / rad,
    the input yoke 0.02 kg m^2, a dynamometer of 0.1 kg m^2 taking 100 N m), its joints at
    ``deg``."""
    from ujoint.cases import BUILTIN_DRIVELINES, read_text

    text = read_text("propshaft-z", BUILTIN_DRIVELINES, "driveline")[0]
    return parse_driveline(text.replace("angle_deg = 3.0", f"angle_deg = {deg}"))


def test_the_multibody_chains_zone_edges_match_the_reduced_models():
    """The Mathieu node at a 10 deg joint in Exudyn (cross and yoke bodies, revolute joints,
    spring-dampers; its own Floquet map): the principal zone's edges within 1e-3 of the
    reduced model's (measured 5e-5: the integrator's period error at 400 steps a turn and
    the cross and yoke's 1e-5 inertia)."""
    from multibody.driveline import ExudynTorsion, period_map

    d = two_joints(3.0, 10.0)
    z = zones(TorsionLinear(d), 0.0, 4.5, 4.7, n_scan=101).intervals
    assert len(z) == 1
    e = ExudynTorsion(d)

    def unstable(nu):
        return period_map(e, nu, 0.0).spectral_radius > 1.0 + 1e-7

    # each multibody edge within 1e-3 of the reduced one: stable just outside, unstable
    # just inside (the zone is 7e-3 wide)
    for edge, inward in ((z[0].nu_lo, 1.0), (z[0].nu_hi, -1.0)):
        assert unstable(edge * (1.0 + 1e-3 * inward))
        assert not unstable(edge * (1.0 - 1e-3 * inward))


def test_the_multibody_chains_growth_matches_the_reduced_models_mode_by_mode():
    """A rig (motor on a coupling, a Z propeller shaft at 10 deg, a dynamometer's inertia
    and 100 N m): inside the principal zone of the second mode every multiplier's modulus
    of the Exudyn chain matches the reduced model's to 1e-4 (measured: 1.017728 against
    1.017793; an exact non-linear chain integrated on its own gives 1.017709)."""
    from multibody.driveline import ExudynTorsion, period_map

    d = _rig(10.0)
    m = TorsionLinear(d)
    nu2 = natural_frequencies(m).nu_n[1]
    z = zones(m, d.gamma_max, 0.98 * nu2, 1.02 * nu2, n_scan=201).intervals
    assert len(z) == 1 and z[0].label == "nu2/1"
    mid = z[0].centre
    red = np.sort(np.abs(m_floquet(m, mid, d.gamma_max)))[::-1]
    mb = np.sort(np.abs(period_map(ExudynTorsion(d), mid, d.gamma_max).multipliers))[::-1]
    assert red[0] > 1.01
    assert mb == pytest.approx(red, abs=1e-4)


def m_floquet(m, nu, gamma):
    from reduced_models.stability import floquet

    return floquet(m, nu, gamma).multipliers[0]


# ---- the exact chain (reduced_models/torsion_exact.py) ------------------------------------
@pytest.mark.parametrize("name", ["propshaft-z", "propshaft-w", "propshaft-phase-error", "rig"])
def test_the_exact_joints_and_nominal_motion_are_the_chains(name):
    """The closed-form joints (phase and offset taken once) reproduce the vector
    construction of ujoint.driveline.Chain at every angle: each joint's output angle and speed
    ratio, and the series of each shaft's nominal motion, to 1e-12."""
    from reduced_models.torsion_exact import TorsionExact

    d = _rig(10.0) if name == "rig" else load_driveline(name)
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

    d = _rig(10.0)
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
     "--segments applies to driveline-torsion only"),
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

    d = _rig(10.0)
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


def test_the_multibody_chain_carries_the_mean_torque_with_its_static_twist():
    """The Exudyn chain's nodes lag the source, on average over two turns, by the torque
    times the compliance from the source (a closed form of the springs in series), to 1 %:
    the load's torque acts against the rotation and with the size the file says."""
    from multibody.driveline import ExudynTorsion

    d = _rig(3.0)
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


def _absolute_chain_multipliers(d, nu, gamma):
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
    hs = np.array([1e-6] * 3 + [1e-6 * Om] * 3)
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
    against the absolute-angle chain written above, every modulus to 1e-7. This decided
    between the exact and the Exudyn chain where their zones there differed by 5 % in width
    (the Exudyn chain's crosses started at the untwisted kinematics; the test below)."""
    from reduced_models.torsion_exact import TorsionExact, multipliers

    d = load_driveline("propshaft-z")
    g, nu = d.gamma_max, 0.180495591
    ours = np.sort(np.abs(multipliers(TorsionExact(d), nu, g).multipliers))
    ref = np.sort(np.abs(_absolute_chain_multipliers(d, nu, g)))
    assert ref[-1] > 1.00004
    assert ours == pytest.approx(ref, abs=1e-7)
