"""ujoint design: the least bearing damping clears the operating range and 0.95 of it does
not (checked by the zones' own root finding, not by the design's box search); margins; the
rules of thumb; bad input."""

import json
import math
from pathlib import Path

import numpy as np
import pytest
from cli_inprocess import run_cli

from comparisons import design, points, rules
from reduced_models.rigid import RigidLinear
from reduced_models.stability import zones
from ujoint.errors import InputError


def _open_in_range(case, gamma_share=1.0):
    """Unstable intervals of the rigid model at gamma_max that reach into the operating
    speeds (scan fine enough for the narrow tongue tips near the least damping)."""
    lo, hi = points.operating_speeds(case)
    z = zones(RigidLinear(case), gamma_share * case.gamma_max, lo, hi, n_scan=8001)
    return [iv for iv in z.intervals if iv.nu_hi >= lo and iv.nu_lo <= hi]


@pytest.mark.parametrize("name", ["lab", "automotive"])
def test_least_bearing_damping_clears_the_range_and_095_of_it_does_not(name, request):
    case = request.getfixturevalue(name)
    res = design.least_change(case, "bearing-damping", "rigid-linear")
    assert res["status"] == "cleared" and res["x"] > 1.0
    change = design.CHANGES["bearing-damping"]
    at = change.apply(case, res["x"])
    assert not _open_in_range(at), "zones left open at the least damping"
    below = change.apply(case, 0.95 * res["x"])
    assert _open_in_range(below), "0.95 of the least damping already clears the range"


def test_a_range_clear_already_says_so(lab):
    # the laboratory shaft at a torque far below every tongue's tip
    calm = lab.replace(gamma_max=1e-6)
    res = design.least_change(calm, "bearing-damping", "rigid-linear")
    assert res["status"] == "clear already" and res["excess_at_case"] <= 0


def test_material_damping_is_not_a_rigid_shafts_variable(lab):
    res = design.least_change(lab, "material-damping", "rigid-linear")
    assert res["status"] == "not applicable"


def test_unknown_change_is_refused(lab):
    with pytest.raises(InputError, match="unknown design change 'damping'"):
        design.least_change(lab, "damping")


# the laboratory's margins (a few seconds; the automotive shaft's low speeds take ten times
# longer, and its whole report is regenerated against docs/design in the slow tier)
@pytest.fixture(scope="module")
def lab_margins():
    from ujoint.cases import load_case

    return design.margins(load_case("lab"), "rigid-linear")


@pytest.mark.xdist_group("lab-margins")  # one worker builds the fixture
def test_margins_onset_is_the_tongue_tip(lab, lab_margins):
    rows = lab_margins
    by = {r["paper_name"]: r for r in rows if r["paper_name"]}
    assert {"I", "II", "III", "IV"} <= set(by)
    model = RigidLinear(lab)
    for name in ("I", "III"):
        r = by[name]
        lo, hi = r["first_seen"]["nu"]
        # just above the onset the zone is open, just below it is not (zones' own scan)
        pad = 0.3 * (hi - lo)
        above = zones(model, 1.01 * r["onset_gamma"], lo - pad, hi + pad, n_scan=4001)
        below = zones(model, 0.99 * r["onset_gamma"], lo - pad, hi + pad, n_scan=4001)
        assert above.intervals and not below.intervals, name
        assert r["status"] == "unstable in the range"
        assert r["torque_margin_pct"] == pytest.approx(
            100 * (r["onset_gamma"] - lab.gamma_max) / lab.gamma_max)


def test_bend_angle_closed_form(lab):
    # cos(bend) = cos(alpha0) cos(delta0); a single angle is the bend itself
    assert rules.bend_angle(lab.replace(delta0=0.0)) == pytest.approx(lab.alpha0)
    assert math.cos(rules.bend_angle(lab)) == pytest.approx(math.cos(lab.alpha0) ** 2)


@pytest.mark.xdist_group("lab-margins")  # one worker builds the fixture
def test_half_critical_rule_flags_zones_it_misses(lab, lab_margins):
    found = rules.rules(lab, lab_margins, "rigid-linear", clear=False)
    half = found[0]
    assert half["verdict"] == "broken"  # nu_n1/2 = 0.033 lies inside 0.0133..2
    # zones II (at nu_n2) and III ((nu_n1 + nu_n2)/2) lie far from half of either critical
    # (zone I, at nu_n1 = 0.0666, happens to lie within 8 % of nu_n2/2 = 0.060)
    assert "II: nu2/1" in half["flag"] and "III: (nu1+nu2)/2" in half["flag"]
    assert "I: nu1/1" not in half["flag"].replace("II: nu2/1", "").replace("III", "")


def test_design_cli_writes_the_report_and_refuses_bad_input(tmp_path, lab):
    # the laboratory shaft on bearings damped above its least damping (0.1194 N s/m, the
    # least-change tests' root): the range is clear already, and the report says so
    toml = (Path(points.__file__).parents[1] / "ujoint" / "data" / "lab.toml").read_text()
    damped = tmp_path / "damped.toml"
    damped.write_text(toml.replace("cx = 1.0e-3", "cx = 0.2").replace("cy = 1.0e-3", "cy = 0.2"))
    code, out, err = run_cli("design", "--case", str(damped), "--change", "bearing-damping",
                             "--out", str(tmp_path), "--quiet")
    assert code == 0, err
    text = (tmp_path / "design.md").read_text()
    assert "least change" in text and "campbell.png" in text and "clear already" in text
    saved = json.loads((tmp_path / "design.json").read_text())
    assert saved["clear"] and saved["changes"]["bearing-damping"]["status"] == "clear already"
    assert (tmp_path / "campbell.png").stat().st_size > 0
    assert (tmp_path / "change_bearing-damping.png").exists()
    code, out, err = run_cli("design", "--case", "lab", "--change", "damping", "--out",
                             str(tmp_path))
    assert code == 2 and "--change" in err and len(err.strip().splitlines()) <= 2
    code, out, err = run_cli("design", "--case", "lab", "--model", "exudyn-rigid", "--out",
                             str(tmp_path))
    assert code == 2 and "--model" in err and "Traceback" not in err


def test_campbell_cli(tmp_path):
    code, out, err = run_cli("campbell", "--case", "lab", "--nu", "0.01:0.2:96", "--gamma",
                             "0.0008", "--out", str(tmp_path), "--quiet")
    assert code == 0, err
    assert (tmp_path / "campbell_laboratory_rigid.png").exists() or any(
        p.suffix == ".png" for p in tmp_path.iterdir())
    assert "crossing" in out
    code, out, err = run_cli("campbell", "--case", "lab", "--model", "exudyn-rigid", "--nu",
                             "0.01:0.2:10", "--out", str(tmp_path))
    assert code == 2 and "Traceback" not in err


def test_nu_min_is_read_and_checked(tmp_path):
    from ujoint.cases import load_case
    from ujoint.errors import CaseError

    text = (points.__file__.rsplit("/", 2)[0] + "/ujoint/data/lab.toml")
    toml = open(text).read().replace("nu_max = 2.0", "nu_min = 0.03\nnu_max = 2.0")
    p = tmp_path / "c.toml"
    p.write_text(toml)
    assert points.operating_speeds(load_case(str(p))) == (0.03, 2.0)
    p.write_text(toml.replace("nu_min = 0.03", "nu_min = 3.0"))
    with pytest.raises(CaseError, match="nu_min"):
        load_case(str(p))
    assert np.isfinite(points.operating_speeds(load_case("lab"))[0])


def test_flutter_row_without_damping_is_in_the_range(lab):
    # the paper (section 7): with C = 0 flutter exists in the entire (nu, Gamma) space
    row = design.flutter_row(lab.replace(cx=0.0, cy=0.0), RigidLinear(lab.replace(cx=0.0, cy=0.0)))
    assert row["status"] == "unstable in the range" and row["onset_gamma"] < 1e-6
    damped = design.flutter_row(lab, RigidLinear(lab))
    assert damped["onset_gamma"] > row["onset_gamma"]


def test_remaining_margins_pick_the_least():
    rows = [{"label": "a", "speed_margin_pct": None, "torque_margin_pct": 3.0},
            {"label": "b", "speed_margin_pct": None, "torque_margin_pct": 1.0},
            {"label": "c", "speed_margin_pct": 12.0, "torque_margin_pct": -50.0}]
    left = design.remaining(rows)
    assert left["torque_zone"] == "b" and left["torque_margin_pct"] == 1.0
    assert left["speed_zone"] == "c" and left["speed_margin_pct"] == 12.0


def test_a_rigid_design_says_which_bending_zones_it_cannot_see(lab, automotive):
    from comparisons.paper import NATURAL_FREQUENCIES

    note = design.missing_zones(design.frozen(lab), "rigid-linear")
    assert len(note) == 1 and "(nu3-nu2)/2" in note[0]
    n = NATURAL_FREQUENCIES["laboratory"]  # the paper's: (1.564 - 0.121) / 2 = 0.7215
    printed = float(note[0].split("nu = ")[1].split(",")[0])
    assert printed == pytest.approx(0.5 * (n[2] - n[1]), rel=2e-3)
    assert design.missing_zones(design.frozen(automotive), "rigid-linear") == []  # nu_max 0.1
    assert design.missing_zones(design.frozen(lab), "flexible") == []


def test_a_tongue_narrower_than_the_grid_is_found(lab):
    # the flexible laboratory shaft at 166.9 times its bearing damping: the 241-speed grid
    # alone misses the zone at (nu3 + nu4) / 2 = 1.566 (0.009 wide, the grid's spacing there
    # 0.034); the emanation point's own window finds it, and zones' fine scan confirms it
    from reduced_models.flexible import FlexibleLinear

    case = design.CHANGES["bearing-damping"].apply(design.frozen(lab), 166.9)
    model = FlexibleLinear(case, 3)
    e = design.box_excess(model, *points.operating_speeds(case), case.gamma_max)
    assert e["excess"] > 0 and 1.55 < e["nu"] < 1.58
    z = zones(model, case.gamma_max, 1.5, 1.62, n_scan=4001)
    assert any(iv.contains(e["nu"]) for iv in z.intervals)
