"""Property-based: whatever case file or range a user writes, the command either gives a
result or one line naming the problem with exit status 2, never a traceback."""

import copy
import json
import math
import os
import tomllib
from pathlib import Path

import numpy as np
from cli_inprocess import run_cli
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

LAB_TEXT = (Path(__file__).parents[1] / "ujoint" / "data" / "lab.toml").read_text()
LAB = tomllib.loads(LAB_TEXT)
SECTIONS = [k for k, v in LAB.items() if isinstance(v, dict)]
# Derandomized so that CI sees the examples that passed here; UJOINT_EXPLORE=N draws N
# fresh random examples per test instead (a bug hunt, run by hand).
EXPLORE = int(os.environ.get("UJOINT_EXPLORE", "0"))
PROFILE = settings(max_examples=EXPLORE or 60, deadline=None, derandomize=not EXPLORE,
                   database=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


def _toml_value(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v == math.inf else
                                             "-inf" if v == -math.inf else repr(v))
    if isinstance(v, int):
        return str(v)
    if isinstance(v, str):
        return json.dumps(v)  # a valid TOML basic string
    return "[" + ", ".join(_toml_value(x) for x in v) + "]"


def _toml(doc):
    lines = [f"{k} = {_toml_value(v)}" for k, v in doc.items() if not isinstance(v, dict)]
    for name, sec in doc.items():
        if isinstance(sec, dict):
            lines.append(f"[{name}]")
            lines += [f"{k} = {_toml_value(v)}" for k, v in sec.items()]
    return "\n".join(lines) + "\n"


values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.sampled_from([0.0, -1.0, 1e-300, 1e300, 0.5, 1.0, 90.0, 44.9, 45.0]),
    st.integers(-10**6, 10**6), st.text(max_size=4), st.booleans(),
    st.lists(st.integers(0, 3), max_size=2))
names = st.text("abcdefghijklmnopqrstuvwxyz_", min_size=1, max_size=8)


OPTIONAL = {"shaft": {"area_moment", "inertia_ratio", "poisson_ratio"},
            "idealization": set(LAB["idealization"])}  # every idealization field has a default


def _breaks_schema(doc) -> bool:
    """True when ``doc`` has an unknown or missing section or key (so it must be refused)."""
    if set(doc) != set(LAB):
        return True
    for name, sec in LAB.items():
        if isinstance(sec, dict):
            have, opt = set(doc[name]) if isinstance(doc[name], dict) else set(), OPTIONAL.get(name, set())
            if not (set(sec) - opt <= have <= set(sec) | opt):
                return True
    return False


@st.composite
def case_texts(draw):
    """The laboratory file with up to three edits, sometimes with its text damaged.
    Returns (text, must_fail): must_fail when the edits break the schema for sure."""
    doc = copy.deepcopy(LAB)
    for _ in range(draw(st.integers(0, 3))):
        action = draw(st.sampled_from(["set", "set", "drop", "add", "add_section"]))
        sec = draw(st.sampled_from(SECTIONS))
        if action == "set":
            doc[sec][draw(st.sampled_from(sorted(doc[sec]) or ["x"]))] = draw(values)
        elif action == "drop" and doc[sec]:
            del doc[sec][draw(st.sampled_from(sorted(doc[sec])))]
        elif action == "add":
            doc[sec][draw(names)] = draw(values)
        elif action == "add_section":
            doc[draw(names)] = {"x": 1.0}
    text, must_fail = _toml(doc), _breaks_schema(doc)
    if draw(st.integers(0, 9)) == 0:  # damaged text: a random insertion
        at = draw(st.integers(0, len(text)))
        text = text[:at] + draw(st.text(max_size=3)) + text[at:]
        must_fail = False  # the damage may happen to be harmless
    return text, must_fail


_cli = run_cli


def _is_one_line_error(code, err):
    lines = err.strip().splitlines()
    return code == 2 and len(lines) == 1 and lines[0].startswith("ujoint: error:")


@PROFILE
@given(case_texts())
def test_any_case_file_gives_a_result_or_one_line(tmp_path, made):
    text, must_fail = made
    path = tmp_path / "case.toml"
    path.write_text(text)
    code, out, err = _cli("frequencies", "--case", str(path), "--model", "flexible", "--json")
    if code == 0:
        assert not must_fail
        doc = json.loads(out)
        assert all(math.isfinite(f) and f > 0 for f in doc["nu_n"])
    else:
        assert _is_one_line_error(code, err), err
        if must_fail:
            assert str(path) in err


numbers = st.one_of(
    st.sampled_from(["0", "-0.1", "1e-300", "1e300", "nan", "inf", "-inf", "", "x", "2e-3",
                     "0.05", "0.08", "0.3", "1.9", "0.0012"]),
    st.floats(-1.0, 3.0).map(lambda v: f"{v:.4g}"))
counts = st.one_of(st.integers(-2, 12).map(str),
                   st.sampled_from(["1000000", "1.5", "", "n"]))  # long valid runs stay out


@st.composite
def ranges(draw):
    a = draw(numbers)
    parts = [a, a if draw(st.integers(0, 4)) == 0 else draw(numbers), draw(counts)]
    k = draw(st.sampled_from([3, 3, 3, 2, 4]))
    return ":".join((parts + ["1"])[:k])


@PROFILE
@given(ranges(), ranges(), st.sampled_from(["rigid", "flexible"]))
def test_any_chart_range_gives_a_result_or_one_line(tmp_path, nu, gamma, model):
    terms = ["--terms", "2"] if model == "flexible" else []  # rigid refuses --terms
    code, out, err = _cli("chart", "--model", model, *terms, "--nu", nu, "--gamma",
                          gamma, "--out", str(tmp_path), "--json", "--no-cache")
    if code == 0:
        doc = json.loads(out)
        res = np.load(tmp_path / doc["files"][0])
        assert np.all(np.isfinite(res["spectral_radius"]))
        assert np.all(res["nu"] > 0) and np.all(res["gamma"] >= 0)
    else:
        assert _is_one_line_error(code, err), err


@PROFILE
@given(st.tuples(numbers, numbers).map(":".join), st.one_of(numbers, st.just("0.0008")),
       st.one_of(st.integers(-3, 50).map(str), st.just("2001")))
def test_any_zone_scan_gives_a_result_or_one_line(nu, gamma, scan):
    code, out, err = _cli("zones", "--nu", nu, "--gamma", gamma, "--scan", scan, "--json",
                          "--no-cache")
    if code == 0:
        doc = json.loads(out)
        for iv in doc["intervals"]:
            assert iv["nu_lo"] <= iv["nu_hi"]
    else:
        assert _is_one_line_error(code, err), err


@settings(PROFILE, max_examples=EXPLORE or 30)
@given(ranges(), st.sampled_from(["0.5", "1e-300", "0", "-1", "nan", "2"]))
def test_any_flutter_range_gives_a_result_or_one_line(nu, gamma_max):
    code, out, err = _cli("flutter", "--nu", nu, "--gamma-max", gamma_max, "--json", "--no-cache")
    if code == 0:
        doc = json.loads(out)
        assert all(g is None or g > 0 for g in doc["gamma_f"])
    else:
        assert _is_one_line_error(code, err), err
