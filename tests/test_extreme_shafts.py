"""Every model runs on every plausible shaft, the extremes of the family included.

The family (:func:`plausible_shafts`): solid and hollow, 0.3-3 m, aluminium to steel, thin
rods to heavy tubes, soft to stiff bearings. Its extreme corners run through every model
(frequencies, and a short time response at a torque); a heavy shaft once made the Exudyn
beam's Newton iteration fail in its first step (an absolute tolerance in newtons that was
scaled down for light machines but never up). Hypothesis draws more shafts for the cheap
reduced models.
"""

import math

import numpy as np
import pytest
import shafts
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from multibody import make_model as make_multibody
from multibody.frequencies import natural_frequencies as multibody_frequencies
from multibody.simulate import simulate as multibody_simulate
from reduced_models import make_model as make_reduced
from reduced_models.frequencies import natural_frequencies
from reduced_models.response import simulate as reduced_simulate
from reduced_models.stability import floquet
from ujoint.cases import parse_case


def case_text(length, outer, wall, E, rho, nu_bearing, zeta=2e-3):
    """A case file for a shaft; the bearing springs put the rigid bearing mode at
    ``nu_bearing`` Omega0 (y) and 1.6x it (x), damped ``zeta``; the box's torque is half the
    one at which the wall (or the rod) yields in shear at 150 MPa."""
    inner = 0.0 if wall is None else outer - wall
    kx, ky, cx, cy, omega0, J = shafts.bearings(length, outer, inner, E, rho, nu_bearing, 2.56,
                                                zeta)
    polar = math.pi / 2 * (outer**4 - inner**4)
    gamma_yield = 150e6 * polar / outer / (2 * J * omega0**2)
    return shafts.case_text("shaft", "a plausible shaft", length, outer, inner, E, rho,
                            (kx, ky, cx, cy), (6.0, 4.0), 1.0, 0.5 * gamma_yield, gamma_yield)


@st.composite
def plausible_shafts(draw):
    length = draw(st.floats(0.3, 3.0))
    outer = draw(st.floats(0.004, 0.02)) * length  # slenderness R / l in 0.004..0.02
    wall = draw(st.sampled_from([None, 0.05, 0.2]))
    E, rho = draw(st.sampled_from([(7.0e10, 2700.0), (2.07e11, 7850.0)]))
    nu_bearing = draw(st.floats(0.05, 0.9))
    return case_text(length, outer, None if wall is None else wall * outer, E, rho, nu_bearing)


# the corners: shortest and longest, thinnest rod and heaviest tube, softest and stiffest
# bearings (the beam's Newton failure was on the heavy, stiff ones)
EXTREMES = {
    "short light rod, soft bearings": case_text(0.3, 0.0012, None, 7.0e10, 2700.0, 0.05),
    "short heavy tube, stiff bearings": case_text(0.3, 0.006, 0.0003, 2.07e11, 7850.0, 0.9),
    "long solid bar, soft bearings": case_text(3.0, 0.06, None, 2.07e11, 7850.0, 0.05),
    "long heavy tube, stiff bearings": case_text(3.0, 0.06, 0.003, 2.07e11, 7850.0, 0.9),
}
REDUCED = ("rigid-linear", "rigid-nonlinear", "rigid-exact", "flexible", "fe")
EXUDYN = ("exudyn-rigid", "exudyn-beam")


def _point(case):
    """A speed below the first bending frequency and a torque inside the range."""
    return 0.3, 0.4 * case.gamma_max


@pytest.mark.parametrize("name", list(EXTREMES))
def test_every_reduced_model_runs_on_the_extremes(name):
    case = parse_case(EXTREMES[name], source=name)
    nu, gamma = _point(case)
    for label in REDUCED:
        # eqs 19-20 are the paper's machine only (its driving-torque law); every other model
        # runs the case's own
        model = make_reduced(label, case.with_idealization(load_law="driving-torque", load="follower")
                             if label == "rigid-nonlinear" else case)
        if label in ("rigid-linear", "flexible", "fe"):
            f = natural_frequencies(model)
            assert len(f.nu_n) >= 2 and np.all(np.isfinite(f.nu_n)) and np.all(f.nu_n > 0), label
            rho = floquet(model, nu, gamma).spectral_radius
            assert np.all(np.isfinite(rho)) and np.all(rho > 0), label
        r = reduced_simulate(model, nu, gamma, 2.0, )
        assert r.tau[-1] > 0 and all(np.all(np.isfinite(v)) for v in r.outputs.values()), label


@pytest.mark.parametrize("name", list(EXTREMES))
def test_every_exudyn_model_runs_on_the_extremes(name):
    case = parse_case(EXTREMES[name], source=name)
    nu, gamma = _point(case)
    for label in EXUDYN:
        model = make_multibody(label, case)
        f = multibody_frequencies(model, n_modes=2)
        assert np.all(np.isfinite(f.nu_n)) and np.all(f.nu_n > 0), label
        r = multibody_simulate(model, nu, gamma, 1.0)  # raised where Newton failed
        assert r.tau[-1] == pytest.approx(2 * math.pi, rel=1e-3), label  # the whole turn
        assert all(np.all(np.isfinite(v)) for v in r.outputs.values()), label


@settings(max_examples=6, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(text=plausible_shafts())
def test_the_linear_reduced_models_run_on_drawn_shafts(text):
    case = parse_case(text, source="<hypothesis>")
    nu, gamma = _point(case)
    for label in ("rigid-linear", "flexible", "fe"):
        model = make_reduced(label, case)
        assert np.all(np.isfinite(natural_frequencies(model).nu_n)), label
        assert np.all(np.isfinite(floquet(model, nu, gamma).spectral_radius)), label


def test_the_beam_runs_on_the_built_in_heavy_shaft():
    """The automotive tube (force scale 2100x the laboratory's): the beam ended in "Newton
    iteration failed at t = 2.06e-05 s" with a tolerance scaled down but never up. Under the
    nominal-power law, the one of the paper's laws the beam does not implement replaced."""
    from ujoint.cases import load_case

    case = load_case("automotive").with_idealization(load_law="nominal-power")
    r = multibody_simulate(make_multibody("exudyn-beam", case), 0.3, 0.0002, 1.0)
    assert r.tau[-1] == pytest.approx(2 * math.pi, rel=1e-3)


def test_the_rayleigh_beam_runs_on_the_laboratory_shaft():
    """Rayleigh's beam removes shear with a shear stiffness 100x Timoshenko's (34 EA on a
    steel rod), whose rounding the Newton floor must take: at the laboratory's 1e-7 N (set
    from EA alone) the 32-element Rayleigh beam failed its first step, in the growth check
    that sets it beside the flexible model. Timoshenko's floor stays that of EA."""
    from comparisons.machines import about_the_axis, beam_machine
    from comparisons.points import straight
    from multibody.simulate import default_settings
    from ujoint.cases import load_case

    case = about_the_axis(beam_machine(straight(load_case("lab")))[0])
    ray = make_multibody("exudyn-beam", case, elements=32, beam_theory="rayleigh")
    assert default_settings(ray, 0.0669).newton_atol > 1e-6
    tim = make_multibody("exudyn-beam", case, elements=32, beam_theory="timoshenko")
    assert default_settings(tim, 0.0669).newton_atol == pytest.approx(1e-7, rel=1e-3)
    r = multibody_simulate(ray, 0.0669, 0.0008, 0.1, initial=(1e-5, 0.0))
    assert r.tau[-1] == pytest.approx(0.2 * math.pi, rel=1e-2)
