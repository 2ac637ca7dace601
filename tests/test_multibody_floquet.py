"""Floquet multipliers of the Exudyn models (multibody/floquet.py) against the reduced models.

The references are the reduced models' own multipliers and zone edges (an independent
model: eq 21, and the consistent flexible model), never numbers produced by the code under
test."""

from pathlib import Path

import numpy as np
import pytest

from comparisons.points import growth_gamma, growth_points, straight, zone
from comparisons.validate import mode_growth
from multibody import make_model
from multibody.floquet import SETTLE_TOL, period_map, zone_edge
from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.multipliers import multipliers
from ujoint.cases import load_case
from ujoint.errors import InputError

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "my_driveline.toml"


@pytest.mark.parametrize("case_name, zone_label", [
    ("lab", "zone I (principal nu1)"),
    ("lab", "zone III (sum (nu1+nu2)/2)"),
    (str(EXAMPLE), "principal nu2"),
])
def test_rigid_growth_mode_by_mode(case_name, zone_label):
    """Growth per revolution within 1e-3 of the rigid Floquet rate,
    mode by mode, in the laboratory's zones and in a case that is not the paper's."""
    c = load_case(case_name)
    sc, g = straight(c), growth_gamma(c)
    nu = growth_points(c, g)[zone_label]
    r = period_map(make_model("exudyn-rigid", sc), nu, g)
    ref = multipliers(RigidLinear(sc), nu, g)
    for k in range(2):
        assert abs(mode_growth(r, k) - mode_growth(ref, k)) < 1e-3, (k, r.growth_per_revolution)
    assert r.error_estimate < 1e-3
    assert r.settings["orbit_m"] == 0.0  # straight joint: the steady motion is the axis


@pytest.mark.slow  # the zone-edge check (tests/test_validate.py) finds the same roots
def test_rigid_zone_edge_by_root_finding(lab):
    """The lower edge of zone I as the root of exudyn-rigid's own spectral radius, within
    1e-4 of the reduced model's monodromy edge (measured 6e-7)."""
    sc, g = straight(lab), growth_gamma(lab)
    z = zone(lab, g)
    centre = 0.5 * (z["nu_lo"] + z["nu_hi"])
    outside = z["nu_lo"] - 0.5 * (z["nu_hi"] - z["nu_lo"])
    e = zone_edge(make_model("exudyn-rigid", sc), g, centre, outside, xtol=1e-5)
    assert abs(e["nu"] - z["nu_lo"]) < 1e-4
    with pytest.raises(InputError, match="must be unstable"):
        zone_edge(make_model("exudyn-rigid", sc), g, outside, centre)


def test_misaligned_joint_settles_a_periodic_steady_motion(lab):
    """At the case's 10/10 deg joint the torque deflects the shaft: the period map is taken
    about a steady motion found by shooting, which repeats to the stated tolerance."""
    g = growth_gamma(lab)
    r = period_map(make_model("exudyn-rigid", lab), 0.0752, g, step_check=False)
    assert r.settings["shooting_steps"] >= 1
    assert r.settings["periodicity"] <= SETTLE_TOL
    assert r.settings["orbit_m"] > 1e-3  # metres: the deflection is real, not round-off


def test_large_steady_motion_reached_by_shortened_steps(lab, monkeypatch):
    """A steady motion farther from the axis than MAX_NEWTON longest steps is reached: the
    shortened steps have their own budget (the automotive zone I centre at Gamma = 2e-4,
    107 mm off the axis, failed after 12 steps of 17.9 mm). Here the step is cut to 1.5 mm,
    so the laboratory's 21.5 mm deflection at nu = 0.0752 needs more than 12 of them; the
    growth is rigid-exact's about its own orbit (128 steps per revolution: within 2e-4)."""
    from multibody import floquet as mbf
    from reduced_models.hooke_exact import RigidExactHooke
    from reduced_models.orbit import orbit_multipliers

    monkeypatch.setattr(mbf, "SHOOTING_STEP", 1.5e-3 / lab.length)
    g = growth_gamma(lab)
    r = period_map(make_model("exudyn-rigid", lab), 0.0752, g, step_check=False,
                   settings={"steps_per_rev": 128})
    assert r.settings["orbit_m"] > mbf.MAX_NEWTON * 1.5e-3
    assert r.settings["periodicity"] <= SETTLE_TOL
    ref = orbit_multipliers(RigidExactHooke(lab), 0.0752, g)
    for k in range(2):
        assert abs(mode_growth(r, k) - mode_growth(ref, k)) < 2e-4


def test_beam_bearing_pair_against_flexible(mb_lab):
    """exudyn-beam (8 elements, its two lowest lateral modes) in zone I: the bearing pair's
    growth within 5 % of the consistent flexible model's. Its displacement perturbations go
    through the Lie-group rotations of the beam nodes (a plain sum of rotation vectors
    failed Newton at 1e-6 m)."""
    sc, g = straight(mb_lab), growth_gamma(mb_lab)
    z = zone(mb_lab, g)
    nu = 0.5 * (z["nu_lo"] + z["nu_hi"])
    r = period_map(make_model("exudyn-beam", sc, elements=8), nu, g, n_modes=2)
    ref = multipliers(FlexibleLinear(sc, 3), nu, g)
    assert r.of_pair(0) == pytest.approx(ref.of_pair(0), rel=0.05)
    assert 0.0 <= r.settings["outside"] < 0.1


def test_beam_forward_differences_against_central(mb_lab):
    """exudyn-beam (8 elements, two modes) in zone I: the forward-difference map (one-sided
    columns, the size of its perturbation error from the quadratic term along the dominant
    eigenvector) against the central one: the spectral radii within ten forward estimates,
    the estimate not zero, and fewer runs."""
    sc, g = straight(mb_lab), growth_gamma(mb_lab)
    z = zone(mb_lab, g)
    nu = 0.5 * (z["nu_lo"] + z["nu_hi"])
    beam = make_model("exudyn-beam", sc, elements=8)
    c = period_map(beam, nu, g, n_modes=2)
    f = period_map(beam, nu, g, n_modes=2, differences="forward")
    # the central estimate is |rho_c - rho_forward| itself, so the forward one is held to
    # the difference: an estimate of its size (0.3..1e4 times it on the laboratory's beam)
    diff = abs(f.spectral_radius - c.spectral_radius)
    assert 0.0 < f.error_estimate < 1e-4
    assert diff <= 10.0 * f.error_estimate, (diff, f.error_estimate)
    # each map 4 m + 1 = 9 runs central, 2 m + 1 = 5 forward and 2 or 4 once for the final
    # map's error, plus the shooting's single runs
    maps = (c.settings["runs"] - c.settings["shooting_steps"]) / 9
    assert maps == round(maps) and f.settings["shooting_steps"] == c.settings["shooting_steps"]
    assert f.settings["runs"] - f.settings["shooting_steps"] in (5 * maps + 2, 5 * maps + 4)
    assert f.settings["differences"] == "forward"
    assert f.of_pair(0) == pytest.approx(c.of_pair(0), rel=1e-4)


@pytest.mark.parametrize("kwargs, match", [
    ({"n_modes": 3}, "exactly 2 lateral modes"),
    ({"perturbation": 0.5}, "perturbation"),
    ({"differences": "backward"}, "differences must be one of central, forward"),
])
def test_bad_input(lab, kwargs, match):
    with pytest.raises(InputError, match=match):
        period_map(make_model("exudyn-rigid", lab), 0.067, 0.0008, **kwargs)


def test_beam_mode_count_checked(lab):
    with pytest.raises(InputError, match="n_modes"):
        period_map(make_model("exudyn-beam", lab, elements=4), 0.067, 0.0008, n_modes=0)


def test_mode_growth_names_modes():
    from ujoint.results import MultiplierResult

    g = np.array([0.3, 0.2, -0.2, -0.3])
    R = MultiplierResult(case="c", model="m", nu=0.1, gamma=0.0, multipliers=np.exp(g / 2),
                         growth_per_revolution=g, growth_per_second=g, mode_nu_n=np.ones(4),
                         mode_index=np.array([1, 0, 0, 1]), mode_share=np.ones(4),
                         error_estimate=0.0, liouville_error=0.0, settings={})
    assert mode_growth(R, 0) == 0.2 and mode_growth(R, 1) == 0.3 and mode_growth(R, 2) is None


def test_ranked_growth_counts_a_complex_pair_once():
    from comparisons.validate import ranked_growth

    class R:
        growth_per_revolution = np.array([0.1, 0.1, -0.2, -0.2])

    assert ranked_growth(R, 0) == 0.1 and ranked_growth(R, 1) == -0.2
    assert ranked_growth(R, 2) is None


def test_stability_lines_mark_zone_one(lab):
    """A line of the chart through zone I: unstable at its centre, stable outside it (the
    reduced model's edges place the points, the multibody model decides)."""
    from multibody.floquet import stability_lines

    sc, g = straight(lab), growth_gamma(lab)
    z = zone(lab, g)
    w = z["nu_hi"] - z["nu_lo"]
    nus = [z["nu_lo"] - 0.5 * w, 0.5 * (z["nu_lo"] + z["nu_hi"]), z["nu_hi"] + 0.5 * w]
    r = stability_lines(make_model("exudyn-rigid", sc), nus, [g], step_check=False)
    assert r["spectral_radius"].shape == (1, 3)
    assert list(r["spectral_radius"][0] > 1.0) == [False, True, False]
