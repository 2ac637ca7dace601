"""The Exudyn multibody model against closed forms, conservation laws and the reduced models.

Expected values come from outside the model: the exact Hooke-joint ratio and its expansion
(:mod:`reduced_models.kinematics`, closed forms), sqrt(K l^2 / J), the roots of eq 34
(own root finder in ``test_frequencies``), energy conservation, and the reduced models.
Runs are short (a few revolutions); long studies live in ``benchmarks/``.
"""

import math

import numpy as np
import pytest

from multibody import make_model
from multibody.energy import energy_balance
from multibody.frequencies import natural_frequencies
from multibody.geometry import nominal_speed_ratio
from multibody.simulate import default_settings, roundoff_floor, simulate
from reduced_models import FlexibleLinear, RigidNonlinear
from reduced_models.frequencies import natural_frequencies as reduced_frequencies
from reduced_models.kinematics import p2_exact, p2_paper, p2_second_order
from reduced_models.response import simulate as reduced_simulate
from tests.test_frequencies import eb_frequencies
from ujoint.cases import load_case
from ujoint.errors import InputError, SolverError


def _spin_error(case, form, steps=1024, revolutions=2):
    """Largest |omega/Omega - form| of an unloaded exudyn-rigid run (shaft on its axis)."""
    m = make_model("exudyn-rigid", case)
    st = default_settings(m, steps_per_rev=steps, newton_rtol=1e-10, newton_atol=1e-12)
    r = simulate(m, 0.067, 0.0, revolutions, settings=st)
    return float(np.max(np.abs(r.outputs["spin"] - form(r.tau, case.alpha0, case.delta0))))


def test_geometry_speed_ratio_is_the_exact_hooke_formula(lab):
    tau = np.linspace(0.0, 7.0, 101)
    for a, d in ((0.17, 0.17), (0.3, -0.1), (0.0, 0.4)):
        assert nominal_speed_ratio(tau, a, d) == pytest.approx(p2_exact(tau, a, d), abs=1e-14)


def test_driven_spin_matches_exact_hooke_joint_ratio(mb_lab):
    # 1024 steps per revolution, tight Newton: the generalized-alpha velocity error (second
    # order; 6.8e-6 at 256, 4.6e-7 at 1024 measured) is below the required 1e-6.
    assert _spin_error(mb_lab, p2_exact) <= 1e-6


def test_driven_spin_against_eq6_is_order_angle_4_and_erratum(mb_lab):
    """The corrected second-order ratio misses the spin by O(angle^4); eq 6 as printed by
    O(angle^2) (its mean is 1 - (a0^2 + d0^2)/2, the erratum in kinematics.py)."""
    small, large = (mb_lab.replace(alpha0=math.radians(a), delta0=math.radians(a)) for a in (6, 12))
    e2 = [_spin_error(c, p2_second_order, steps=1024) for c in (small, large)]
    e6 = [_spin_error(c, p2_paper, steps=1024) for c in (small, large)]
    assert 12.0 < e2[1] / e2[0] < 20.0  # doubling the angle: x 16
    assert 3.5 < e6[1] / e6[0] < 4.5  # x 4
    assert e6[0] == pytest.approx(math.radians(6) ** 2, rel=0.05)  # the constant offset


@pytest.mark.parametrize("name", ["exudyn-rigid", "exudyn-beam"])
def test_straight_unloaded_shaft_stays_on_its_axis(mb_lab, name):
    case = mb_lab.replace(alpha0=0.0, delta0=0.0)
    m = make_model(name, case, elements=8 if name == "exudyn-beam" else None)
    r = simulate(m, 0.067, 0.0, 3)
    # the beam's Newton residual floor (1e-7 N) allows ~1e-12 m and a spin error of 2e-8
    assert r.peak("U@1") < 1e-9 and r.peak("V@1") < 1e-9
    assert r.outputs["spin"] == pytest.approx(1.0, abs=1e-7)


@pytest.mark.parametrize("name", ["exudyn-rigid", "exudyn-beam"])
def test_straight_loaded_quiet_shaft_keeps_exact_spin(mb_lab, name):
    """Straight joint under load (Gamma = 0.0008) from a 2e-8 rad start, default settings,
    every step sampled over 6 revolutions (past the odd revolutions where a rotation-vector
    node meets its 2 pi singularity). The Hooke ratio of a straight joint is exactly 1.
    Tolerances: spin within 1e-8 (measured 5e-11 beam, 7e-12 rigid; the rotation-vector
    cross gave a 5e-6 kick at revolution 3 with full Newton), lateral within 2e-7 m (start
    9e-9 m; measured below 2e-8 m; the rotation-vector rigid shaft jumped to 5e-4 m at
    revolution 5, and so did the beam at revolution 3 with modified Newton)."""
    case = mb_lab.replace(alpha0=0.0, delta0=0.0)
    m = make_model(name, case, elements=16 if name == "exudyn-beam" else None)
    steps = default_settings(m, 0.0669).steps_per_rev
    st = default_settings(m, 0.0669, samples_per_rev=steps)
    r = simulate(m, 0.0669, 0.0008, 6, initial=(2e-8, 0.0), settings=st)
    assert np.max(np.abs(r.outputs["spin"] - 1.0)) < 1e-8
    assert np.max(np.hypot(r.outputs["U@1"], r.outputs["V@1"])) < 2e-7


@pytest.mark.parametrize("straight, gamma, start", [(False, 0.0002, 0.0), (True, 0.0008, 2e-8)])
def test_beam_default_newton_matches_full_newton(mb_lab, straight, gamma, start):
    """The beam's default (modified Newton, one Jacobian per step) against full Newton:
    at forced resonance (angled joint) and in a quiet loaded state (straight joint, 2e-8
    rad start), 3 revolutions, 8 elements. Tolerance 1e-6 of the peak plus 1e-12 m:
    measured 3e-8 of the peak at resonance and 1e-15 m in the quiet state (the
    rotation-vector cross made it 5e-4 m)."""
    case = mb_lab.replace(alpha0=0.0, delta0=0.0) if straight else mb_lab
    m = make_model("exudyn-beam", case, elements=8)
    runs = [simulate(m, 0.0605, gamma, 3, initial=(start, 0.0),
                     settings=default_settings(m, 0.0605, **kw))
            for kw in ({}, {"modified_newton": False})]
    assert runs[0].settings["modified_newton"] and runs[0].settings["jacobian_every_step"]
    for k in ("U@1", "V@1"):
        a, b = runs[0].outputs[k], runs[1].outputs[k]
        assert np.max(np.abs(a - b)) <= 1e-6 * np.max(np.abs(b)) + 1e-12


def test_energy_conserved_without_damping_and_torque(mb_lab):
    """Angled joint, 1 and 2 deg perturbation, no dampers, no load: the driving constraint's
    work equals the change of mechanical energy. Tolerance 1e-5 of the energy content:
    measured 4.7e-7 at 1024 steps per revolution, 2.4e-5 at 256 (generalized-alpha's energy
    error, second order); the rotation-vector nodes gave 1.5e-5 at 1024."""
    m = make_model("exudyn-rigid", mb_lab.replace(cx=0.0, cy=0.0))
    st = default_settings(m, steps_per_rev=1024, samples_per_rev=1024)
    r = simulate(m, 0.0605, 0.0, 10, initial=(0.02, 0.03), settings=st)
    eb = energy_balance(m, r)
    assert eb.dissipated[-1] == 0.0 and eb.load_work[-1] == 0.0
    assert eb.relative_residual() < 1e-5


def test_power_balance_with_load_and_damping(mb_lab):
    """W_drive + W_load - D = Delta(KE + PE) at the forced-resonance point. Tolerance 1e-5
    of the transmitted work (measured 4.1e-6 at 256 steps, 2.6e-7 at 1024) and 1 % of the
    dissipated energy, the smallest term."""
    m = make_model("exudyn-rigid", mb_lab)
    st = default_settings(m, steps_per_rev=1024, samples_per_rev=1024)
    r = simulate(m, 0.0605, 0.0002, 10, initial=(0.02, 0.03), settings=st)
    eb = energy_balance(m, r)
    assert eb.relative_residual() < 1e-5
    assert abs(eb.residual[-1]) < 0.01 * eb.dissipated[-1]
    # the driving torque averages T0 (power-consistent load): within the inertial share
    assert np.mean(r.outputs["torque"][r.revolutions > 5]) == pytest.approx(mb_lab.torque(0.0002),
                                                                             rel=0.03)


@pytest.mark.parametrize("case_name", ["lab", "automotive"])
def test_rigid_frequencies_are_sqrt_k(case_name, request):
    """sqrt(K~) within 5e-5 with a straight joint: damping lowers the damped frequency by
    zeta^2 / 2 (1.5e-5 automotive) and the cross-piece (1 % of the polar inertia) turns with
    a tilt about the driving arm (2.3e-5 automotive); laboratory < 1e-6. At the 10/10 deg
    joint a tilt also turns the shaft about its axis (Hooke coupling), adding polar inertia:
    -1e-4 for the automotive tube (eta = 4.6e-3). Required: 0.5 %."""
    case = request.getfixturevalue(case_name)
    expect = sorted([math.sqrt(case.Kx_t), math.sqrt(case.Ky_t)])
    straight = natural_frequencies(make_model("exudyn-rigid", case.replace(alpha0=0.0, delta0=0.0)))
    assert straight.nu_n == pytest.approx(expect, rel=5e-5)
    r = natural_frequencies(make_model("exudyn-rigid", case))
    assert r.nu_n == pytest.approx(expect, rel=2e-4)
    assert set(r.to_dict()) >= {"case", "model", "nu", "nu_n", "damping_ratio", "whirl"}


@pytest.mark.parametrize("case_name", ["lab", "automotive"])
def test_beam_bending_frequency_converges_to_eq34(case_name, request):
    """Euler-Bernoulli limit of the beam, 8/16/32/64 elements, against the exact root of
    eq 34: errors fall about 4x per doubling (two-node elements; measured 2.24, 0.55, 0.13,
    0.02 % automotive), 64 elements are within 0.05 %, and the Richardson extrapolation of
    32 and 64 is within 2e-4 plus the shear left by the x 100 stiffness; the rigid-like modes
    are within 0.05 % at every mesh. Straight joint, as eq 34
    assumes: at 10/10 deg the automotive y-plane bending mode is 0.08 % lower (the Hooke
    coupling of root slope and spin, see test_rigid_frequencies_are_sqrt_k). Cross-piece
    inertia 1e-6 of the polar inertia: the default 1 % turns with the root slope of the
    y-plane mode and lowers it by 2e-4 (automotive)."""
    case = request.getfixturevalue(case_name).replace(alpha0=0.0, delta0=0.0)
    exact = {"x-plane": eb_frequencies(case.kx_beam, 2), "y-plane": eb_frequencies(case.ky_beam, 2)}
    errs, freqs = [], []
    for n in (8, 16, 32, 64):
        r = natural_frequencies(make_model("exudyn-beam", case, elements=n,
                                           beam_theory="euler-bernoulli",
                                           cross_inertia=1e-6 * case.Jz), n_modes=4)
        kinds = r.extras["kind"]
        ref = np.array([exact[k][kinds[:i].count(k)] for i, k in enumerate(kinds)])
        e = r.nu_n / ref - 1.0
        assert np.all(np.abs(e[:2]) < 5e-4)
        errs.append(np.max(np.abs(e[2:])))
        freqs.append(r.nu_n[2:] / ref[2:])
    ratios = np.array(errs[:-1]) / np.array(errs[1:])
    # second order until the 1e-4 left by the x 100 shear stiffness shows at 64 elements
    assert np.all((ratios[:2] > 3.5) & (ratios[:2] < 5.0)), (errs, ratios)
    assert errs[-1] < 5e-4
    richardson = (4.0 * freqs[-1] - freqs[-2]) / 3.0
    # what remains is the shear of the x 100 stiffness: 1/100 of the closed-form Timoshenko
    # estimate for the first bending pair (2.7e-4 on the automotive tube, Cowper's thin-tube
    # correction 0.53)
    assert np.all(np.abs(richardson - 1.0) < 2e-4 + case.shear_error(1) / 100), richardson


def test_beam_rayleigh_limit_matches_weak_form_reduced_model(mb_lab, mb_automotive):
    """With shear removed the beam is a Rayleigh beam; its first bending pair agrees with
    the reduced flexible model in the weak (consistent) rotary form to the mesh error
    (+0.14 % at 32 elements), not with the paper's strong form on the automotive shaft."""
    for case in (mb_lab, mb_automotive):
        mb = natural_frequencies(make_model("exudyn-beam", case, elements=32,
                                            beam_theory="rayleigh"), n_modes=4).nu_n
        red = reduced_frequencies(FlexibleLinear(case, terms=6, rotary="consistent")).nu_n[:4]
        assert mb == pytest.approx(red, rel=2.5e-3)


def test_exudyn_rigid_follows_reduced_nonlinear_model(lab):
    """Same bearing law (fixed axes), torque applied at once in both: at nu = 0.04 (no
    resonance) the bearing-end angles agree to 2 % of their peak over 15 revolutions.
    Measured: 0.36 % (gamma) and 0.91 % (beta) at the default 1024 steps per revolution;
    0.30 % and 0.73 % at 4096, the modelling difference (the reduced model takes the spin
    and the joint moment from the undeflected joint)."""
    case = lab.with_idealization(bearing="fixed-axes")  # the paper's load law in both
    m = make_model("exudyn-rigid", case, ramp_revolutions=0.0)
    r = simulate(m, 0.04, 0.0002, 15)
    red = reduced_simulate(RigidNonlinear(case), 0.04, 0.0002, 15)
    for k in ("gamma", "beta"):
        dev = np.max(np.abs(r.outputs[k] - red.outputs[k]))
        assert dev < 0.02 * red.peak(k), k


def test_paper_bearing_law_follows_reduced_paper_law(lab):
    """The paper's bearing law (eqs 9-12) in both models from a 5 / 3 deg start: 3 % of the
    peak (measured 1.2 % gamma, 0.53 % beta)."""
    g0, b0 = math.radians(5.0), math.radians(3.0)
    m = make_model("exudyn-rigid", lab, ramp_revolutions=0.0)  # the paper's laws in both
    r = simulate(m, 0.0605, 0.0002, 8, initial=(g0, b0))
    red = reduced_simulate(RigidNonlinear(lab), 0.0605, 0.0002, 8,
                           np.array([g0, b0, 0.0, 0.0]))
    for k in ("gamma", "beta"):
        assert np.max(np.abs(r.outputs[k] - red.outputs[k])) < 0.03 * red.peak(k), k


def test_time_step_convergence_of_reference_response(mb_lab):
    """Forced-resonance response, 8 revolutions: the default step (640 per revolution here)
    lies within 0.5 % of the peak from a 4x finer run, and halving it cuts the deviation
    about 4x (second order)."""
    m = make_model("exudyn-rigid", mb_lab)
    n0 = default_settings(m, 0.0605).steps_per_rev
    runs = {k: simulate(m, 0.0605, 0.0002, 8, settings=default_settings(m, steps_per_rev=k * n0))
            for k in (1, 2, 4)}
    dev = {k: np.max(np.abs(runs[k].outputs["U@1"] - runs[4].outputs["U@1"]))
           / runs[4].peak("U@1") for k in (1, 2)}
    assert dev[1] < 5e-3
    assert dev[2] < dev[1] / 2.5


# ---- failures are loud ---------------------------------------------------------------------
def test_displacement_beyond_sanity_bound_stops_the_run(mb_lab):
    m = make_model("exudyn-rigid", mb_lab)
    with pytest.raises(SolverError, match=r"laboratory, exudyn-rigid.*sanity bound.*t = "):
        simulate(m, 0.067, 0.001, 3, max_deflection=1e-4)


def test_spin_outside_kinematic_band_stops_the_run(mb_lab):
    m = make_model("exudyn-rigid", mb_lab)
    with pytest.raises(SolverError, match=r"spin ratio .* outside the kinematically possible"):
        simulate(m, 0.067, 1.0, 2, max_deflection=1e3,
                 settings=default_settings(m, steps_per_rev=64))


def test_newton_failure_is_reported_not_returned(mb_lab):
    """Exudyn's default absolute tolerance (1e-10 N) is below the beam's round-off residual
    (EA ~ 3.7e6 N): Newton fails, and the run says so (docs/multibody.md, "Exudyn facts")."""
    m = make_model("exudyn-beam", mb_lab, elements=8)
    with pytest.raises(SolverError, match=r"exudyn-beam.*Newton iteration failed at t = "):
        simulate(m, 0.067, 0.0008, 1, settings=default_settings(m, newton_atol=1e-10,
                                                                modified_newton=True))


def test_bad_arguments(mb_lab):
    with pytest.raises(InputError, match="elements"):
        make_model("exudyn-beam", mb_lab, elements=7)
    with pytest.raises(InputError, match="exudyn-rigid: unknown option 'elements'"):
        make_model("exudyn-rigid", mb_lab, elements=8)
    with pytest.raises(InputError, match="end must be one of"):
        make_model("exudyn-rigid", mb_lab, end="soft")
    with pytest.raises(InputError, match="nu must be 0"):
        natural_frequencies(make_model("exudyn-rigid", mb_lab), nu=0.1)
    m = make_model("exudyn-rigid", mb_lab)
    with pytest.raises(InputError, match="nu"):
        simulate(m, 0.0, 0.0, 1)
    with pytest.raises(InputError, match="samples_per_rev"):
        simulate(m, 0.05, 0.0, 1, settings=default_settings(m, samples_per_rev=100))


def test_result_saves_and_plots(mb_lab, tmp_path):
    from ujoint.plotting import save

    r = simulate(make_model("exudyn-beam", mb_lab, elements=8), 0.0605, 0.0002, 2)
    r.save(tmp_path / "run.npz")
    data = np.load(tmp_path / "run.npz")
    assert set(data.files) >= {"tau", "out_gamma", "out_U@0.5", "out_spin", "out_torque"}
    save(r.plot(["U@0.5", "V@0.5"]), tmp_path / "run.png")
    assert (tmp_path / "run.png").stat().st_size > 1000


def test_newton_tolerance_scales_with_a_light_machine(mb_lab):
    """1e-8 N is the laboratory's; a shaft with 1/300 of its force scale J Omega0^2 / l gets
    1/300 of it (at 1e-8 N its flutter rate came out 10x low), and a heavy one more: at 1e-7 N
    the beam's Newton iteration failed on the automotive tube (force scale 4e4 x the
    laboratory's) in the first step."""
    from multibody.simulate import LAB_FORCE_SCALE

    light = mb_lab.replace(length=0.3, youngs_modulus=7e10, density=2700.0, outer_radius=6e-4,
                        area_moment_given=None, inertia_ratio_given=None, kx=0.0536, ky=0.0214)
    assert LAB_FORCE_SCALE == pytest.approx(mb_lab.force_scale, rel=1e-4)  # the laboratory's, stated
    assert light.force_scale < LAB_FORCE_SCALE / 100
    for name, base in (("exudyn-rigid", 1e-8), ("exudyn-beam", 1e-7)):
        model = make_model(name, light)
        st = default_settings(model)
        # the beam's floor: the rounding of its axial forces, EA eps n (here 6x the scaled value)
        floor = roundoff_floor(model) if name == "exudyn-beam" else 0.0
        assert st.newton_atol == pytest.approx(max(base * light.force_scale / LAB_FORCE_SCALE, floor))
        assert default_settings(make_model(name, mb_lab)).newton_atol == pytest.approx(base, rel=1e-4)
        heavy = load_case("automotive")
        assert default_settings(make_model(name, heavy)).newton_atol == pytest.approx(
            base * heavy.force_scale / LAB_FORCE_SCALE)
