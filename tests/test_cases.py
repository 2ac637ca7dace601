"""Cases: loading, validation errors naming file and field, derived groups."""

import math
from pathlib import Path

import pytest

from ujoint.cases import load_case, parse_case
from ujoint.data import __file__ as _data_init
from ujoint.errors import CaseError

LAB_TEXT = (Path(_data_init).parent / "lab.toml").read_text()


def test_builtin_cases_load(lab, automotive):
    assert lab.name == "laboratory" and automotive.name == "automotive"
    assert lab.alpha0 == pytest.approx(math.radians(10))


def test_omega0_matches_paper_rpm_conversions(lab):
    # Section 6: nu = 0.02 is 54 rpm and nu = 0.14 is 376 rpm. With the stated E I we get
    # 54.2 and 379.1 rpm: the paper's conversions imply an Omega0 about 0.8 % lower
    # (README, "Differences from the paper"), so they are matched to 1 % only.
    assert lab.rpm(0.02) == pytest.approx(54, rel=0.01)
    assert lab.rpm(0.14) == pytest.approx(376, rel=0.01)


def test_groups_against_hand_formulas(lab):
    rhoA = 7830.0 * math.pi * 2.4e-3**2
    m = rhoA * 0.46
    J = m * 0.46**2 / 3
    om0 = (math.pi / 0.46) ** 2 * math.sqrt(2.07e11 * 2.53e-11 / rhoA)
    assert lab.omega0 == pytest.approx(om0, rel=1e-14)
    assert lab.Kx_t == pytest.approx(0.46**2 * 25.17 / (J * om0**2), rel=1e-14)
    assert lab.Cy_t == pytest.approx(0.46**2 * 1e-3 / (J * om0), rel=1e-14)
    assert lab.X2 == pytest.approx(1 / math.pi**4, rel=1e-12)
    assert lab.gamma1(1.0) == pytest.approx(2.0 / 3.0, rel=1e-14)
    assert lab.torque(0.001) == pytest.approx(2 * J * om0**2 * 0.001, rel=1e-14)
    assert lab.d1 == pytest.approx(1e-3 / (rhoA * om0 * 0.46), rel=1e-14)
    # The paper's damping ratio for the laboratory shaft: "about 0.001" for both modes.
    assert 0.0005 < lab.zeta_beta < lab.zeta_gamma < 0.0015


def test_defaults_from_geometry():
    text = LAB_TEXT.replace("area_moment = 2.53e-11", "").replace("inertia_ratio = 3.96e-5", "")
    c = parse_case(text)
    assert c.area_moment == pytest.approx(math.pi / 4 * 2.4e-3**4)
    assert c.eta == pytest.approx(1.5 * 2.4e-3**2 / 0.46**2)


def test_damping_ratio_override(lab):
    c = lab.with_damping_ratio(0.01)
    assert c.zeta_beta == pytest.approx(0.01) and c.zeta_gamma == pytest.approx(0.01)


@pytest.mark.parametrize(
    "old,new,field",
    [
        ("length = 0.46", "length = -0.46", "shaft.length"),
        ("length = 0.46", "lenght = 0.46", "shaft.lenght"),
        ("youngs_modulus = 2.07e11", "", "shaft.youngs_modulus"),
        ("density = 7830.0", "density = 0.0", "shaft.density"),
        ("outer_radius = 2.40e-3", "outer_radius = 0", "shaft.outer_radius"),
        ("inner_radius = 0.0", "inner_radius = 3.0e-3", "shaft.inner_radius"),
        ("kx = 25.17", "kx = -1.0", "bearing.kx"),
        ("cy = 1.0e-3", "cy = -1.0e-3", "bearing.cy"),
        ("cx = 1.0e-3", "cx = nan", "bearing.cx"),
        ("ky = 7.74", "ky = inf", "bearing.ky"),
        ("alpha0_deg = 10.0", 'alpha0_deg = "ten"', "joint.alpha0_deg"),
        ("[operating_range]", "[operating_rang]", "operating_rang"),
        ("density = 7830.0", "density = 7830.0\npoisson_ratio = 0.5", "shaft.poisson_ratio"),
        ("density = 7830.0", "density = 7830.0\npoisson_ratio = -0.1", "shaft.poisson_ratio"),
    ],
)
def test_invalid_fields_are_named(tmp_path, old, new, field):
    assert old in LAB_TEXT
    path = tmp_path / "bad.toml"
    path.write_text(LAB_TEXT.replace(old, new, 1))
    with pytest.raises(CaseError) as err:
        load_case(path)
    msg = str(err.value)
    assert str(path) in msg and field in msg


def test_malformed_toml(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text("name = 'x'\n[shaft\n")
    with pytest.raises(CaseError, match="broken.toml: malformed TOML"):
        load_case(path)


def test_unknown_case_name():
    with pytest.raises(CaseError, match="not a built-in case"):
        load_case("no-such-case")


def test_beam_section_groups(lab):
    """Shear modulus, Timoshenko factor and torsional stiffness of a solid steel rod."""
    G = 2.07e11 / 2.6
    assert lab.shear_modulus == pytest.approx(G)
    assert lab.shear_correction == pytest.approx(7.8 / 8.8)
    assert lab.torsional_stiffness == pytest.approx(G * 2 * 2.53e-11)
    assert lab.polar_inertia_per_length * lab.length == pytest.approx(lab.Jz)
