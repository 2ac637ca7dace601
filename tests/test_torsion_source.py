"""A torque-driven source (``[driver] kind = "torque"``): an inertia driven by the mean
torque, its speed held by a constant-speed load, in every torsional family, against
references outside them: Mathieu's equation (scipy.special), the rod with a tip inertia
(a textbook frequency equation), the springs in series, and the other families."""

import math

import numpy as np
import pytest
from chains import HEAD, PINION, RANGE, TUBE, assert_multibody_zone_edges, joint, second_zone_middle, shaft
from scipy.optimize import brentq
from scipy.special import mathieu_a, mathieu_b

from reduced_models.frequencies import natural_frequencies
from reduced_models.stability import zones
from reduced_models.torsion import TorsionLinear
from ujoint.driveline_case import parse_driveline
from ujoint.errors import CaseError

ROD = shaft("rod", 1.4, 0.0381, 0.0360, "rigid")
JS = 0.1  # kg m^2: the source's inertia


def source(inertia=JS, extra=""):
    return f'[driver]\nkind = "torque"\nsource_inertia = {inertia}\n{extra}'


def node_on_a_joint(deg, torque=0.0):
    """One free node: the source's inertia, through a joint of ``deg`` and a rod's torsional
    spring, against a constant-speed load taking ``torque`` N m."""
    return parse_driveline(HEAD + source() + joint(deg) + ROD
                           + f"[load]\ntorque = {torque}\n" + RANGE)


def mathieu_edges(d, order):
    """The zone of ``order`` of J_s y'' + k g'^2 y = 0, g'^2 = 1 + 4 tan^2(b / 2) cos 2 tau:
    Mathieu's a = k / J_s Omega^2, |q| = 2 tan^2(b / 2) k / J_s Omega^2, in nu."""
    k = d.shafts[0].torsional_spring
    unit = JS * d.omega0 ** 2
    A = k / unit
    Q = 2.0 * math.tan(d.joints[0].angle / 2.0) ** 2 * k / unit
    c = math.sqrt(A) / order
    return c, sorted(brentq(lambda nu: A / nu ** 2 - f(order, Q / nu ** 2), 0.9 * c, 1.1 * c,
                            xtol=1e-14) for f in (mathieu_a, mathieu_b))


@pytest.mark.parametrize("table, field", [
    ('[driver]\nkind = "turbine"\n', "driver.kind"),
    ('[driver]\nkind = "torque"\n', "driver.source_inertia"),
    ('[driver]\nkind = "torque"\nsource_inertia = -1.0\n', "driver.source_inertia"),
    ("[driver]\nsource_inertia = 0.1\n", "driver.source_inertia"),
    ('[driver]\nkind = "torque"\nsource_inertia = 0.1\n[load]\nkind = "inertia"\n'
     "inertia = 1.0\ndamping = 2.0\n", "driver.kind"),
])
def test_a_bad_torque_driven_source_is_named(table, field):
    with pytest.raises(CaseError, match=f"field '{field}'"):
        parse_driveline(HEAD + joint(3.0) + TUBE + joint(3.0, 180.0) + PINION + table + RANGE)


def test_a_torque_driven_source_on_a_coupling_is_two_nodes_and_its_damper_between_them():
    d = parse_driveline(HEAD + source(0.3, "stiffness = 2e4\ninertia = 0.05\ndamping = 3.0\n")
                        + joint(3.0) + TUBE + joint(3.0, 180.0) + PINION + RANGE)
    m = TorsionLinear(d)
    assert m.dof_names == ("source", "driver", "tube.1")
    M, C, K = m.constant_physical(1.0, 0.0)
    assert M[0, 0] * d.J == pytest.approx(0.3) and M[1, 1] * d.J == pytest.approx(0.05)
    # the coupling's damper acts on the twist rate: no damping of the rigid turning
    assert C[0, 0] > 0 and C[0, 1] == pytest.approx(-C[0, 0]) and C[1, 1] == pytest.approx(C[0, 0])
    assert np.allclose(K, K.T) and np.all(np.linalg.eigvalsh(K) > 0)
    assert d.idealization.as_dict()["driver"] == "torque, elastic coupling"


@pytest.mark.parametrize("order", [1, 2])
def test_a_torque_driven_source_on_a_joint_is_mathieus_equation(order):
    """The source's inertia J_s, a 10 deg joint, a rod of stiffness k to a constant-speed
    load: J_s y'' + k g'^2 y = 0 at no torque (the mirror of the prescribed source's Mathieu
    node), its zones between scipy's a_n and b_n to 1e-6 in speed."""
    d = node_on_a_joint(10.0)
    m = TorsionLinear(d)
    assert m.dof_names == ("source",)
    c, ref = mathieu_edges(d, order)
    span = 0.03 if order == 1 else 0.005
    z = zones(m, 0.0, (1 - span) * c, (1 + span) * c, n_scan=201).intervals
    assert len(z) == 1
    assert z[0].nu_lo == pytest.approx(ref[0], rel=1e-6)
    assert z[0].nu_hi == pytest.approx(ref[1], rel=1e-6)


def test_the_continuous_chain_from_a_torque_driven_source_is_the_rod_with_a_tip_inertia():
    """A straight joint, a rod to a constant-speed load, the source's inertia J_s at its
    other end: x tan x = I_rod / J_s, x = omega l / c (the textbook rod fixed at one end with
    an inertia at the other). The transfer-matrix equation of the driveline-frequencies
    check gives its root to 1e-10, and the lumped chain converges to it."""
    from comparisons.checks.driveline.frequencies import continuous_frequencies

    d = node_on_a_joint(0.0)
    s = d.shafts[0]
    x = brentq(lambda x: x * math.tan(x) - s.polar_inertia / JS, 1e-9, math.pi / 2 - 1e-12)
    g = s.youngs_modulus / (2.0 * (1.0 + s.poisson_ratio))
    exact = x * math.sqrt(g / s.density) / s.length
    assert continuous_frequencies(d, 1.5 * exact)[0] == pytest.approx(exact, rel=1e-10)
    err = [abs(natural_frequencies(TorsionLinear(d, segments=n)).nu_n[0] * d.omega0 / exact - 1)
           for n in (2, 4, 8, 16)]
    assert err[-1] < 1e-3
    assert all(b < 0.6 * a for a, b in zip(err, err[1:]))


def test_the_exact_chain_from_a_torque_driven_source_places_the_zone_of_the_linear_model():
    """At a 3 deg joint and under torque (the source ahead of the load by T0 / k), the exact
    chain's spectral radius is above 1 at the linear model's zone centre and 1 (undamped)
    a zone width outside it; its steady motion is the static twist's to a hundredth of the
    twist (the source's torque balances the chain's: without it the source would sit T0 / k
    from there)."""
    from reduced_models.torsion_exact import TorsionExact, multipliers

    d = node_on_a_joint(3.0, torque=400.0)
    g = d.gamma_max
    z = zones(TorsionLinear(d), g, 0.98 * mathieu_edges(d, 1)[0], 1.02 * mathieu_edges(d, 1)[0],
              n_scan=201).intervals
    assert len(z) == 1
    ex = TorsionExact(d)
    w = z[0].nu_hi - z[0].nu_lo
    mid = multipliers(ex, z[0].centre, g)
    assert mid.spectral_radius > 1.0 + 1e-4
    twist = 400.0 / d.shafts[0].torsional_spring
    assert abs(mid.settings["orbit_state"][0]) < 1e-2 * twist
    for nu in (z[0].nu_lo - w, z[0].nu_hi + w):
        assert abs(multipliers(ex, nu, g).spectral_radius - 1.0) < 1e-7


def test_the_multibody_chain_from_a_torque_driven_source_has_the_reduced_models_zone():
    """The same node in Exudyn (the source a free body under the torque about its axis):
    the principal zone's edges within 1e-3 of the linear model's, as for a prescribed
    source."""
    d = node_on_a_joint(10.0)
    c = mathieu_edges(d, 1)[0]
    z = zones(TorsionLinear(d), 0.0, 0.97 * c, 1.03 * c, n_scan=101).intervals
    assert len(z) == 1
    assert_multibody_zone_edges(d, z[0].nu_lo, z[0].nu_hi)


def test_the_multibody_chain_from_a_torque_driven_source_leads_the_load_by_its_twist():
    """A source on a coupling, a Z propeller shaft at 3 deg, a constant-speed load taking
    400 N m: on average over two turns every node leads the load by the torque times its
    compliance to the load (the springs in series), to 1 %, the source by all of it: the
    source's torque drives the chain (the wrong sign would put the source behind)."""
    from multibody.driveline import ExudynTorsion

    d = parse_driveline(HEAD + source(0.3, "stiffness = 2e4\ninertia = 0.05\n") + joint(3.0)
                        + TUBE + joint(3.0, 180.0) + PINION + "[load]\ntorque = 400.0\n" + RANGE)
    T0 = 400.0
    t, a, _ = ExudynTorsion(d).run(1.0, d.gamma_max, 4.0)
    k = [d.driver.stiffness, d.shafts[0].torsional_spring, d.shafts[1].torsional_spring]
    load = d.omega0 * t - T0 * sum(1 / x for x in k)  # the load's prescribed angle
    lead = (a - load[None, :])[:, len(t) // 2:].mean(axis=1)
    expected = T0 * np.cumsum([1 / x for x in k][::-1])[::-1]
    assert lead == pytest.approx(expected, rel=1e-2)


def test_a_damped_torque_driven_chain_grows_alike_in_every_family():
    """The engine bench of examples/ (a torque-driven source of 0.25 kg m^2 on a coupling,
    a Z propeller shaft, a constant-speed load taking 100 N m) at 10 deg joints, with the
    coupling's damper (0.05 N m s / rad: more closes the zone), in the middle of the principal zone of its second mode (the tube's
    own twist): every multiplier's modulus of the Exudyn chain matches the exact chain's
    (both with the exact joints) to 1e-5 (measured 1.9e-6), and both the linear model's to
    2e-4 (measured 1.0e-4: its O(R^2), R = 2 tan^2(5 deg)); the damper acts on the
    coupling's twist rate in all three (on the source's own rate it would move the smallest
    multiplier, the coupling mode's, by 3e-3; on the yoke's, others by up to 1.6e-4)."""
    from pathlib import Path

    from multibody.driveline import ExudynTorsion, period_map
    from reduced_models.torsion_exact import TorsionExact, multipliers

    text = (Path(__file__).parents[1] / "examples" / "engine_bench.toml").read_text()
    d = parse_driveline(text.replace("angle_deg = 3.0", "angle_deg = 10.0")
                        .replace("inertia = 0.02\n", "inertia = 0.02\ndamping = 0.05\n"))
    mid, red = second_zone_middle(d)
    ex = np.sort(np.abs(multipliers(TorsionExact(d), mid, d.gamma_max).multipliers))[::-1]
    mb = np.sort(np.abs(period_map(ExudynTorsion(d), mid, d.gamma_max).multipliers))[::-1]
    # growing in the zone; the damper (a damping ratio of 1e-3) damps the coupling's mode
    assert red[0] > 1.01 and red[-1] < 0.99
    assert mb == pytest.approx(ex, abs=1e-5)
    assert ex == pytest.approx(red, abs=2e-4)
    assert mb == pytest.approx(red, abs=2e-4)
