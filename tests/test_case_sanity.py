"""Unit slips in a case file are refused (or warned about) before any work; runs of days
are refused before they start."""

import contextlib
import io
import math
import warnings
from pathlib import Path

import pytest

from ujoint.cases import CONSISTENCY, _check_groups, load_case, parse_case
from ujoint.cli import main
from ujoint.errors import CaseError, CaseWarning, InputError

ROOT = Path(__file__).parents[1]
LAB_TEXT = (ROOT / "ujoint" / "data" / "lab.toml").read_text()


def _cli(*args):
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(args))
        except SystemExit as exc:
            code = exc.code
    return code, out.getvalue(), err.getvalue()


def _edit(tmp_path, old, new):
    assert old in LAB_TEXT, old
    path = tmp_path / "case.toml"
    path.write_text(LAB_TEXT.replace(old, new, 1))
    return path


@pytest.mark.parametrize("spec", ["lab", "automotive"]
                         + sorted(str(p) for p in (ROOT / "examples").glob("*.toml")))
def test_shipped_cases_load_without_warnings(spec):
    """The laboratory values are 3 % off the geometry on purpose, automotive's eta 4.6 %:
    neither is worth a warning. A shipped driveline (examples/engine_bench.toml) loads as
    one."""
    from ujoint.driveline_case import load_machine

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load_machine(spec)


@pytest.mark.parametrize("old,new,field,needles", [
    ("length = 0.46", "length = 1e-5", "shaft.length", ["metres", "0.001 .. 1000 m"]),
    ("length = 0.46", "length = 1e-300", "shaft.length", ["metres"]),
    ("length = 0.46", "length = 5e3", "shaft.length", ["metres"]),
    ("length = 0.46", "length = 460", "shaft.length", ["wire", "mm", "write 0.46"]),
    ("outer_radius = 2.40e-3", "outer_radius = 2.4", "shaft.outer_radius",
     ["disc, not a shaft", "mm", "write 0.0024"]),
    ("youngs_modulus = 2.07e11", "youngs_modulus = 207", "shaft.youngs_modulus",
     ["GPa", "write 2.07e+11"]),
    ("youngs_modulus = 2.07e11", "youngs_modulus = 207000", "shaft.youngs_modulus",
     ["MPa", "write 2.07e+11"]),
    ("youngs_modulus = 2.07e11", "youngs_modulus = 1e20", "shaft.youngs_modulus", ["GPa"]),
    ("density = 7830.0", "density = 7.83", "shaft.density", ["g/cm^3", "write 7830"]),
    ("density = 7830.0", "density = 1e6", "shaft.density", ["kg/m^3"]),
    ("area_moment = 2.53e-11", "area_moment = 25.3", "shaft.area_moment", ["m^4", "unit slip"]),
    ("inertia_ratio = 3.96e-5", "inertia_ratio = 1.0", "shaft.inertia_ratio", ["unit slip"]),
])
def test_unit_slips_are_refused(tmp_path, old, new, field, needles):
    path = _edit(tmp_path, old, new)
    with pytest.raises(CaseError) as err:
        load_case(path)
    msg = str(err.value)
    assert msg.startswith(f"{path}: field '{field}': ") and "\n" not in msg
    for needle in needles:
        assert needle in msg, (needle, msg)


def test_tiny_length_is_one_line_not_an_overflow(tmp_path):
    """It used to end in an OverflowError traceback from Omega0 = (pi / l)^2 ..."""
    code, out, err = _cli("frequencies", "--case", str(_edit(tmp_path, "length = 0.46",
                                                             "length = 1e-300")))
    assert code == 2 and out == ""
    assert err.strip().splitlines() == [err.strip()] and "shaft.length" in err
    assert "Traceback" not in err


@pytest.mark.parametrize("old,new,field", [
    ("area_moment = 2.53e-11", "area_moment = 2.2e-11", "shaft.area_moment"),
    ("area_moment = 2.53e-11", "area_moment = 2.8e-11", "shaft.area_moment"),
    ("inertia_ratio = 3.96e-5", "inertia_ratio = 4.5e-5", "shaft.inertia_ratio"),
])
def test_stated_values_off_the_geometry_warn(tmp_path, old, new, field):
    path = _edit(tmp_path, old, new)
    with pytest.warns(CaseWarning) as caught:
        case = load_case(path)
    assert len(caught) == 1
    msg = str(caught[0].message)
    assert msg.startswith(f"{path}: field '{field}': ") and "%" in msg
    assert case.area_moment == case.area_moment_given  # the stated value is still used


def test_small_differences_do_not_warn(tmp_path):
    geo = math.pi / 4 * 2.4e-3**4
    for ratio in (1 - 0.9 * CONSISTENCY, 1 + 0.9 * CONSISTENCY, 1.0):
        text = LAB_TEXT.replace("area_moment = 2.53e-11", f"area_moment = {ratio * geo!r}")
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            parse_case(text)


def test_automotive_stated_eta_is_inside_the_band(automotive):
    geo = 1.5 * (automotive.outer_radius**2 + automotive.inner_radius**2) / automotive.length**2
    assert 1.0 < automotive.eta / geo < 1.0 + CONSISTENCY  # 4.6 %: close, but no warning


def test_cli_prints_a_warning_as_one_line(tmp_path):
    path = _edit(tmp_path, "area_moment = 2.53e-11", "area_moment = 2.2e-11")
    code, out, err = _cli("frequencies", "--case", str(path))
    assert code == 0 and "nu_n" in out
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"ujoint: warning: {path}: field 'shaft.area_moment': ")
    assert "CaseWarning" not in err and ".py:" not in err


def test_refused_case_gives_only_its_error(tmp_path):
    """Warnings come after every check: a refused file is one error line, nothing else."""
    path = tmp_path / "case.toml"
    path.write_text(LAB_TEXT.replace("area_moment = 2.53e-11", "area_moment = 2.2e-11")
                    .replace("youngs_modulus = 2.07e11", "youngs_modulus = 207"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(CaseError, match="youngs_modulus"):
            load_case(path)
    code, _, err = _cli("frequencies", "--case", str(path))
    assert code == 2 and len(err.strip().splitlines()) == 1 and "warning" not in err


def test_non_finite_derived_groups_are_refused(lab):
    with pytest.raises(CaseError, match="derived groups|derived group"):
        _check_groups(lab.replace(length=1e-200), "somewhere.toml")


# ---- runs of days ------------------------------------------------------------------
@pytest.fixture
def no_integration(monkeypatch):
    import multibody.simulate

    def integrated(*a, **k):
        raise AssertionError("the run started")

    monkeypatch.setattr(multibody.simulate, "simulate", integrated)


@pytest.mark.parametrize("model,args", [
    ("exudyn-beam", ["--nu", "1e-6", "--revolutions", "1"]),
    ("exudyn-rigid", ["--nu", "1e-5", "--revolutions", "20"]),
    ("exudyn-rigid", ["--nu", "0.05", "--revolutions", "1e5", "--steps-per-rev", "256"]),
])
def test_very_long_multibody_runs_are_refused(model, args, no_integration):
    code, out, err = _cli("simulate", "--model", model, "--gamma", "0", *args)
    lines = err.strip().splitlines()
    assert code == 2 and out == "" and len(lines) == 1, err
    line = lines[0]
    assert line.startswith(f"ujoint: error: {model}: ") and "time steps (about " in line
    for flag in ("--nu", "--revolutions", "--steps-per-rev"):
        assert flag in line


def test_run_length_limits_live_in_multibody(lab):
    from multibody import make_model
    from multibody.simulate import MAX_STEPS, StepSettings, check_run_length

    rigid, beam = make_model("exudyn-rigid", lab), make_model("exudyn-beam", lab)
    st = StepSettings(steps_per_rev=1000)
    for model, shaft in ((rigid, "rigid"), (beam, "beam")):
        limit = MAX_STEPS[shaft]
        assert check_run_length(model, st, limit / 1000) == limit  # at the limit: allowed
        lim = f"{limit:.0e}".replace("+", r"\+")
        with pytest.raises(InputError, match=rf"{lim} time steps \(about [\d.]+ (h|min)\), more "
                                             rf"than the limit {lim}"):
            check_run_length(model, st, limit / 1000 + 0.5)


def test_ordinary_multibody_run_is_not_refused(tmp_path):
    code, out, err = _cli("simulate", "--model", "exudyn-rigid", "--nu", "0.05", "--gamma", "0",
                          "--revolutions", "1", "--json")
    assert code == 0, err
