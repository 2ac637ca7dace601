"""End options of the Exudyn beam (``end="pinned"``, ``"cross"``) and its material
(Kelvin-Voigt) damping.

Expected values come from outside the code under test: the kinematics of a pin (the end
point does not move), the power balance of a machine at constant speed (driving torque =
load torque), the speed ratio of a straight cardan pair (1), and the closed-form decay and
growth of a Kelvin-Voigt (rotating-damped) bending mode, ``-(mu / 2) omega_n^2 (1 -+ Omega /
omega_n)`` for the forward / backward whirl (Jeffcott rotor; docs/torque.md). Small meshes
(8 elements) and short runs: about 25 s in all.
"""

import math

import numpy as np
import pytest

from multibody import make_model
from multibody.modal import lateral_modes, run_growth
from multibody.simulate import default_settings, simulate
from ujoint.errors import InputError


@pytest.fixture(scope="module")
def straight(mb_lab):
    return mb_lab.replace(alpha0=0.0, delta0=0.0)


# ---- arguments -------------------------------------------------------------------------------
@pytest.mark.parametrize("kwargs, name", [
    (dict(end="pinned", shaft="rigid"), "end"),
    (dict(end="cross", shaft="rigid"), "end"),
    (dict(end="bearing", load_inertia=1e-6), "load_inertia"),
    (dict(end="cross", load_inertia=-1.0), "load_inertia"),
    (dict(end="soft"), "end"),
])
def test_bad_argument_combinations_name_the_argument(straight, kwargs, name):
    from multibody.model import ExudynModel

    kwargs = {"shaft": "beam", "elements": 8, **kwargs}
    with pytest.raises(InputError, match=name):
        ExudynModel(straight, **kwargs)


def test_cross_end_needs_the_semitangential_load(straight):
    """The second cross realizes the semitangential load: a case with another load refuses
    it, naming the field."""
    with pytest.raises(InputError, match=r"idealization.load = 'follower'"):
        make_model("exudyn-beam", straight.with_idealization(load="follower"), elements=8,
                   end="cross")


def test_pinned_end_refuses_a_rigid_tilt_start(straight):
    m = make_model("exudyn-beam", straight, elements=8, end="pinned")
    with pytest.raises(InputError, match="initial"):
        simulate(m, 0.02, 0.0, 1.0, initial=(1e-3, 0.0))


def test_reduced_equivalent(straight):
    def eq(case=straight, **kw):
        return make_model("exudyn-beam", case, elements=8, **kw).reduced_equivalent()
    assert eq() == {"end": "bearing", "material_damping_ratio": 0.0}
    assert eq(end="pinned") == {"end": "pinned", "material_damping_ratio": 0.0}
    semi = straight.with_idealization(load="semitangential")
    m = make_model("exudyn-beam", semi, elements=8, end="cross")
    assert m.reduced_equivalent()["end"] == "pinned"
    assert m.load_type == "axial"  # on the load shaft, about its fixed axis
    damped = straight.replace(material_damping_ratio=0.005)
    assert make_model("exudyn-beam", damped, elements=8).reduced_equivalent()[
        "material_damping_ratio"] == 0.005
    assert make_model("exudyn-rigid", damped).reduced_equivalent()["material_damping_ratio"] == 0


def test_pinned_ends_have_no_bearing_pair(straight):
    """Pinned at both ends: the first lateral pair is a bending pair (order 1), near the
    pinned-pinned value nu_n = 1 (X2 = 1 / pi^4); 2-node elements are ~2 % stiff at 8."""
    semi = straight.with_idealization(load="semitangential")
    for end in ("pinned", "cross"):
        md = lateral_modes(make_model("exudyn-beam", semi, elements=8, end=end))
        assert 0 not in md.pairs and md.pairs[0] == 1
        assert md.nu_n[md.pair(1)] == pytest.approx([1.0, 1.0], rel=0.03)
        assert md.nu_n[md.pair(2)] == pytest.approx([4.0, 4.0], rel=0.1)


# ---- the pinned end ----------------------------------------------------------------------------
def test_pinned_end_holds_the_end_point_under_a_tilt_start(straight):
    """Start: every node given the velocity of a rigid tilt of the shaft about O (1e-3 rad/s
    about x and y), which the pin forbids. The end point stays at (0, 0, l) to round-off,
    while mid-span moves by ~1e-6 m; loaded (follower, Gamma = 0.0008), 1 revolution."""
    m = make_model("exudyn-beam", straight, elements=8, end="pinned")
    b = m.build(0.0, 0.0)
    dv = np.zeros(len(b.mbs.systemData.GetODE2Coordinates()))
    w, n = 1e-3, len(b.nodes)
    for i, node in enumerate(b.nodes):
        j = b.mbs.GetNodeODE2Index(node)
        z = straight.length * i / (n - 1)
        dv[j], dv[j + 1] = w * z, -w * z
    r = simulate(m, 0.02, 0.0008, 1.0, initial_velocity=dv)
    o = r.outputs
    mid = np.max(np.hypot(o["U@0.5"], o["V@0.5"]))
    assert mid > 5e-7
    assert np.max(np.hypot(o["U@1"], o["V@1"])) < 1e-12
    assert np.max(np.abs(r.raw["end"][:, 3] - straight.length)) < 1e-12


# ---- the second cross --------------------------------------------------------------------------
def test_cross_transmits_the_torque_and_keeps_the_spin(straight):
    """Straight joint, Gamma = 0.0008, 4 revolutions (2 of torque ramp). After the ramp every
    body turns at the constant speed Omega and the shaft's torsional wind-up is constant, so
    the power balance makes the mean driving torque equal to the load torque T0; what is
    left is the ringing of the torsion mode (~1e4 rad/s, ripple ~1e-9 of T0) and the Newton
    residual. Tolerance 1e-6 of T0 (measured 4e-10). The driven shaft (joint end) and the
    load shaft turn at Omega (ratio 1 to 1e-8 after the ramp; during the ramp the load
    shaft lags by the rate of the torsional wind-up, measured 0.8 %), and the cross holds
    the shaft's end on the axis."""
    m = make_model("exudyn-beam", straight.with_idealization(load="semitangential"),
                   elements=8, end="cross")
    r = simulate(m, 0.02, 0.0008, 4.0)
    o = r.outputs
    after = r.tau / (2 * math.pi) >= 2.0 + 1e-9
    T0 = straight.torque(0.0008)
    # revolutions 2-4: two whole revolutions at full torque
    assert np.mean(o["torque"][after]) == pytest.approx(T0, rel=1e-6)
    assert np.max(np.abs(o["spin"] - 1.0)) < 1e-8
    load_spin = r.raw["load_omega"][:, 3] / (0.02 * straight.omega0)
    assert np.max(np.abs(load_spin[after] - 1.0)) < 1e-5
    assert np.max(np.hypot(o["U@1"], o["V@1"])) < 1e-12


# ---- material damping --------------------------------------------------------------------------
def _decay(case, end, nu, seconds, window, steps=None):
    m = make_model("exudyn-beam", case, elements=8, end=end, ramp_revolutions=0.0)
    md = lateral_modes(m)
    n = steps or default_settings(m, nu).steps_per_rev
    st = default_settings(m, nu, steps_per_rev=n, samples_per_rev=n)
    revs = seconds * nu * case.omega0 / (2 * math.pi)
    r = simulate(m, nu, 0.0, revs, initial_velocity=md.kick({("pair", 1): 1e-6}), settings=st,
                 record_nodes=True)
    g = run_growth(md, r, window=window, orders=[1])[1]
    return g, md.omega[md.pair(1)]


@pytest.mark.parametrize("end", ["bearing", "pinned"])
def test_material_damping_decay_at_low_speed(straight, end):
    """nu = 0.003, no torque, bearing dampers removed, zeta_m = 0.5 %: the first bending pair
    decays at (mu / 2) omega_n^2 = zeta_m omega_n^2 / Omega0 (mu = 2 zeta_m / Omega0; the
    spin's correction -+Omega / omega_n is 0.2 % and cancels in the pair's energy), omega_n
    the beam's own at-rest pair. Within 5 %: the bearing springs carry 0.2-0.7 % of the
    mode's energy undamped, the 2-node elements' shear strain ~1-2 % at 8 elements.
    (Note: this is zeta_m nu_n omega_n, not zeta_m omega_n; the two differ by nu_n = 1.6
    for the bearing end.) Measured: fixed -3.552 against -3.635 /s, pinned -1.463 against
    -1.474 /s."""
    case = straight.replace(cx=0.0, cy=0.0, material_damping_ratio=0.005)
    g, w = _decay(case, end, 0.003, 1.5, (0.1, 1.5))
    expected = -0.5 * case.kelvin_voigt_time * float(np.mean(w**2))
    assert g.r2 > 0.999 and not g.roundoff
    assert g.rate_per_s == pytest.approx(expected, rel=0.05)


def test_material_damping_is_rotating_damping(straight):
    """Above the first bending critical speed the Kelvin-Voigt damping, acting on the strain
    rate seen by the spinning material, destabilizes the forward whirl (Jeffcott): growth
    (mu / 2) omega_n^2 (Omega / omega_n - 1). Pinned ends, zeta_m = 1 %, nu = 2 (twice the
    critical speed), no torque; the backward whirl decays at 3x that rate, so after 0.2 s
    the pair's energy grows at the forward rate. Damping in the fixed frame would make both
    decay. Measured 2.825 against 2.835 /s; tolerance 3 %."""
    case = straight.replace(material_damping_ratio=0.01)
    nu = 2.0
    g, w = _decay(case, "pinned", nu, 0.6, (0.2, 0.6), steps=192)
    wn = float(np.mean(w))
    Om = nu * case.omega0
    expected = 0.5 * case.kelvin_voigt_time * wn**2 * (Om / wn - 1.0)
    assert expected > 0
    assert g.rate_per_s == pytest.approx(expected, rel=0.03)
