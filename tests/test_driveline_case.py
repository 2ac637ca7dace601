"""Driveline files (ujoint.driveline_case): the built-in examples, the checks that name the
element, a single-joint case as a driveline, and ``ujoint kinematics``."""

import json
import math
import subprocess
import sys

import numpy as np
import pytest

from ujoint.driveline_case import (
    KinematicsResult,
    driveline_names,
    kinematics,
    load_any,
    load_driveline,
    parse_driveline,
)
from ujoint.errors import CaseError

TUBE = """
[[shaft]]
name = "tube"
length = 1.4
youngs_modulus = 2.07e11
density = 7850.0
outer_radius = 0.0381
inner_radius = 0.0360
"""
PINION = """
[[shaft]]
name = "pinion"
length = 0.15
youngs_modulus = 2.07e11
density = 7850.0
outer_radius = 0.02
inner_radius = 0.0
support = "rigid"
"""
HEAD = 'name = "d"\ndescription = "a driveline"\n'
RANGE = "[operating_range]\nrpm_max = 5000.0\n"


def joint(deg, plane=0.0, phase=0.0):
    return f"[[joint]]\nangle_deg = {deg}\nplane_deg = {plane}\nphase_deg = {phase}\n"


GOOD = HEAD + joint(3.0) + TUBE + joint(3.0, 180.0) + PINION + RANGE


def test_the_built_in_drivelines():
    """Z and W: constant velocity at the output to round-off, the tube running like one 3 deg
    joint; the phasing error: the residual of two 3 deg joints 10 deg out of phase, to second
    order 3 sqrt(2 sin 10 deg) deg."""
    assert driveline_names() == ["propshaft-phase-error", "propshaft-w", "propshaft-z"]
    b = math.radians(3.0)
    for name in ("propshaft-z", "propshaft-w"):
        r = kinematics(load_driveline(name))
        assert r.residual["fluctuation"] < 1e-13
        assert r.shafts[0]["min"] == pytest.approx(math.cos(b), abs=1e-12)
        assert r.shafts[0]["max"] == pytest.approx(1 / math.cos(b), abs=1e-12)
    r = kinematics(load_driveline("propshaft-phase-error"))
    est = 3.0 * math.sqrt(2.0 * math.sin(math.radians(10.0)))
    assert r.residual["second_order_deg"] == pytest.approx(est, rel=1e-9)
    assert r.residual["equivalent_angle_deg"] == pytest.approx(est, rel=1e-3)  # O(angle^4)


def test_the_tube_groups_against_their_textbook_forms():
    """The tube's first pinned-pinned critical f = pi / (2 l^2) sqrt(EI / m') (Hz) and its
    torsional stiffness G (pi / 2)(ro^4 - ri^4) / l."""
    s = load_driveline("propshaft-z").shafts[0]
    ro, ri, E, rho, length = 0.0381, 0.0360, 2.07e11, 7850.0, 1.4
    inertia = math.pi * (ro ** 4 - ri ** 4) / 4
    m = rho * math.pi * (ro ** 2 - ri ** 2)
    f = math.pi / (2 * length ** 2) * math.sqrt(E * inertia / m)
    assert s.pinned_critical_rpm == pytest.approx(60 * f, rel=1e-12)
    G = E / 2.6
    assert s.torsional_spring == pytest.approx(G * math.pi / 2 * (ro ** 4 - ri ** 4) / length,
                                                  rel=1e-12)
    assert s.support == "joints"


@pytest.mark.parametrize("name", ["lab", "automotive"])
def test_a_single_joint_case_is_the_driveline_of_its_joint(name):
    from reduced_models.kinematics import p2_exact
    from ujoint.cases import load_case

    c = load_case(name)
    r = kinematics(load_any(name))
    assert np.max(np.abs(r.speed[1] - p2_exact(r.tau, c.alpha0, c.delta0))) < 1e-12
    cb = math.cos(c.alpha0) * math.cos(c.delta0)  # the total angle of the compound joint
    assert r.residual["equivalent_angle_deg"] == pytest.approx(math.degrees(math.acos(cb)),
                                                               abs=1e-9)
    assert r.rpm_max == pytest.approx(c.rpm(c.nu_max))


def test_the_result_saves_and_loads_back(tmp_path):
    r = kinematics(parse_driveline(GOOD, "<good>"))
    for suffix in (".json", ".npz"):
        r.save(tmp_path / f"k{suffix}")
        back = KinematicsResult.load(tmp_path / f"k{suffix}")
        assert np.array_equal(back.speed, r.speed) and back.residual == r.residual
        assert back.shafts == r.shafts


@pytest.mark.parametrize("text, message", [
    (HEAD + joint(3.0) + TUBE + joint(3.0) + RANGE,
     "the chain does not close: 2 joints and 1 shafts: joint 2 has no shaft after it"),
    (HEAD + joint(3.0) + TUBE + PINION + RANGE,
     "the chain does not close: 1 joints and 2 shafts: shaft 2 has no joint before it"),
    (HEAD + joint(3.0) + TUBE + joint(46.0) + PINION + RANGE, "joint 2 angle 46 deg is outside"),
    (HEAD + joint(3.0) + TUBE + joint(3.0) + TUBE + RANGE,
     "shaft 2 \\('tube'\\): has a joint at one end only and neither a bearing nor support"),
    (HEAD + joint(3.0) + TUBE + joint(3.0) + PINION.replace('"rigid"', '"joints"') + RANGE,
     "shaft 2 \\('pinion'\\): has a joint at one end only, so the crosses cannot hold it"),
    (HEAD + joint(3.0) + TUBE + joint(3.0) + PINION.replace('"rigid"', '"glue"') + RANGE,
     "shaft 2 \\('pinion'\\): field 'support': must be one of"),
    (HEAD + joint(3.0).replace("plane_deg", "plain_deg") + TUBE + joint(3.0) + PINION + RANGE,
     "joint 1: unknown key 'plain_deg'"),
    (HEAD + joint(3.0) + TUBE.replace("length = 1.4", "length = 1400.0") + joint(3.0) + PINION
     + RANGE, "shaft 1 \\('tube'\\): field 'length': 1400 m is outside the plausible range"),
    (HEAD + joint(3.0) + TUBE.replace("0.0360", "0.04") + joint(3.0) + PINION + RANGE,
     "shaft 1 \\('tube'\\): field 'inner_radius': must lie in"),
    (HEAD + joint(3.0) + TUBE + joint(3.0) + PINION.replace('support = "rigid"',
                                                           "[shaft.bearing]\nkx = 1e6") + RANGE,
     "shaft 2 \\('pinion'\\): field 'bearing': must be a table of exactly kx, ky, cx, cy"),
    (HEAD + joint(3.0) + TUBE + joint(3.0) + PINION, "field 'operating_range.rpm_max': missing"),
    (HEAD + joint("'x'") + TUBE + joint(3.0) + PINION + RANGE,
     "joint 1: field 'angle_deg': must be a finite number"),
])
def test_bad_drivelines_name_the_element(text, message):
    with pytest.raises(CaseError, match=message) as e:
        parse_driveline(text, "prop.toml")
    assert str(e.value).startswith("prop.toml: ")


def test_a_case_loader_refuses_a_driveline_in_one_line(tmp_path):
    from ujoint.cases import load_case

    p = tmp_path / "prop.toml"
    p.write_text(GOOD)
    with pytest.raises(CaseError, match="a driveline .* `ujoint kinematics` and the driveline models"):
        load_case(p)
    with pytest.raises(CaseError, match="case 'propshaft-z': a driveline"):
        load_case("propshaft-z")


def _ujoint(*args):
    return subprocess.run([sys.executable, "-m", "ujoint", *args], capture_output=True, text=True)


def test_kinematics_from_the_command_line(tmp_path):
    p = tmp_path / "prop.toml"
    p.write_text(GOOD)
    r = _ujoint("kinematics", "--case", str(p), "--json", "--out", str(tmp_path / "o"))
    assert r.returncode == 0, r.stderr
    doc = json.loads(r.stdout)
    assert doc["residual"]["fluctuation"] < 1e-13 and len(doc["shafts"]) == 2
    assert (tmp_path / "o" / "kinematics_d.png").stat().st_size > 10_000
    bad = tmp_path / "bad.toml"
    bad.write_text(GOOD.replace("angle_deg = 3.0", "angle_deg = 60.0", 1))
    r = _ujoint("kinematics", "--case", str(bad))
    assert r.returncode == 2 and r.stderr.count("\n") == 1
    assert "joint 1 angle 60 deg" in r.stderr and "Traceback" not in r.stderr
    r = _ujoint("frequencies", "--case", str(bad))
    assert r.returncode == 2 and "a driveline" in r.stderr and r.stderr.count("\n") == 1
