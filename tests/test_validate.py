"""Cross-model assertions: the quick checks of ``ujoint validate``, through the same code.

Each check already compares independent models (reduced against Exudyn, both against the
Floquet engine) at its stated tolerance; these tests require the verdict and spot-check the
numbers behind it. About 3 minutes in all.
"""

import json
import subprocess
import sys

import numpy as np
import pytest

from comparisons.validate import CHECKS, run_check


@pytest.fixture(scope="module")
def out(tmp_path_factory):
    return tmp_path_factory.mktemp("validate")


def _by_metric(r, text):
    """The counted verdict whose metric is ``text`` (else the one that starts with it)."""
    counted = [v for v in r.verdicts if v.counts]
    (v,) = [v for v in counted if v.metric == text] or [
        v for v in counted if v.metric.startswith(text)]
    return v


@pytest.mark.parametrize("case_name", ["lab", "automotive"])
def test_frequencies_check(case_name, request, out):
    r = run_check("frequencies", request.getfixturevalue(case_name), out, quick=True)
    assert r.passed, [v.describe() for v in r.verdicts]
    assert len([v for v in r.verdicts if v.counts]) == 6
    assert {v.tolerance for v in r.verdicts if v.counts} == {0.01}  # not loosened
    assert all(v.deviation < 0.01 for v in r.verdicts if v.counts)
    assert r.paper_verdicts  # both are the paper's machines (reference = ...)
    assert (out / r.figure).stat().st_size > 0


@pytest.mark.parametrize("case_name", ["lab", "automotive"])
def test_kinematics_check_on_any_polar_inertia(case_name, request, out):
    # the automotive tube's polar inertia tilts it on its bearing (the spin moves 2.8e-5 off
    # the undeflected joint's ratio, 14x the tolerance): exudyn-rigid is compared with the same
    # machine's exact joint, which has that physics, so the check runs (it was skipped before)
    case = request.getfixturevalue(case_name)
    r = run_check("kinematics", case, out, quick=True)
    assert r.passed, [v.describe() for v in r.verdicts]
    assert r.metrics["exudyn vs rigid-exact"] < 2e-6
    if case_name == "automotive":
        assert r.metrics["rigid-exact vs exact Hooke (tilt)"] > 1e-5
    # eq 6 as printed is off by its constant (alpha0^2 + delta0^2)/2 (the erratum)
    assert r.metrics["exudyn vs eq 6 printed"] == pytest.approx(
        r.metrics["eq 6 mean offset (alpha0^2 + delta0^2)/2"], rel=0.05)


def test_growth_check(lab, out):
    r = run_check("growth", lab, out, quick=True, thorough=True)
    assert r.passed, [v.describe() for v in r.verdicts]
    # every verdict by magnitude: fits within 5 % of the rate (floor 1e-3 /rev), growing or
    # decaying alike; the multipliers mode by mode within 1e-3 /rev
    assert {v.comparison for v in r.verdicts} == {"abs"}
    for v in r.verdicts:
        assert v.tolerance in (pytest.approx(max(0.05 * abs(v.reference), 1e-3)), 1e-3), v.describe()
    zone1 = r.metrics["zone I (principal nu1)"]
    assert zone1["exudyn-rigid"] == pytest.approx(zone1["floquet rigid"], rel=0.01)
    # exudyn-rigid's own multipliers, both modes at every point (10 verdicts)
    modal = [v for v in r.verdicts if "exudyn-rigid Floquet" in v.metric]
    assert len(modal) == 2 * len(r.metrics) and all(v.deviation < 1e-3 for v in modal)


@pytest.mark.slow  # 50 s; the default depth's test below checks the roots in 20 s
def test_zone_edge_check(lab, out):
    """exudyn-rigid's zone I edges, as roots of its spectral radius (measured 6e-7, 5e-7)
    and by bisection on its growth sign (1.2e-5, 8e-6), match the monodromy edges from
    start points that do not know them."""
    r = run_check("zone-edge", lab, out, quick=True, thorough=True)
    assert r.passed, [v.describe() for v in r.verdicts]
    assert all(v.deviation < 1e-4 for v in r.verdicts)
    roots = [v for v in r.verdicts if "Floquet root" in v.metric]
    assert len(roots) == 2 and all(v.deviation < 1e-5 for v in roots)
    assert {v.tolerance for v in r.verdicts} == {1e-4, 2e-4}
    nus = [s["nu"] for s in r.details["samples"]]
    assert min(abs(x - v.reference) for x in nus for v in r.verdicts) > 0  # not placed on it


def test_without_thorough_the_multipliers_decide(lab, out):
    """The default depth runs no time response where the multipliers decide: the zone
    edges are the roots of exudyn-rigid's spectral radius alone, still within 1e-5."""
    r = run_check("zone-edge", lab, out, quick=True)
    assert r.passed, [v.describe() for v in r.verdicts]
    assert [v.metric for v in r.verdicts] == [f"{k} edge: exudyn-rigid (Floquet root)"
                                              for k in ("lower", "upper")]
    assert r.details["runs"] == 0 and r.details["samples"] == []
    assert all(v.deviation < 1e-5 for v in r.verdicts)


@pytest.mark.slow  # 3-4 min: 300-revolution runs of three models and two attractors
def test_nonlinear_check(lab, out):
    r = run_check("fig15", lab, out, quick=True)  # the former name still works
    assert r.name == "nonlinear" and r.passed
    assert _by_metric(r, "attractor peak |gamma|: exudyn-rigid").tolerance == 0.10
    assert _by_metric(r, "rigid-linear growth factor").tolerance == 100.0
    assert r.metrics["rigid-linear growth factor (150 rev)"] > 100
    att = r.details["attractors"]
    assert all(a["kind"] == "periodic" and a["periods"] == 2 for a in att.values())
    assert r.paper_verdicts and r.paper_agrees is False  # Fig 15's 43 deg: README


@pytest.mark.slow  # 4-7 min: six steady-state branches (the slow tier and ujoint validate run it)
def test_forced_check(lab, out):
    r = run_check("forced", lab, out, quick=True)
    assert r.passed, [v.describe() for v in r.verdicts]
    counted = {v.tolerance for v in r.verdicts if v.counts}
    assert counted == {0.001, 0.02, 0.005, 0.01, 0}
    folds = [v for v in r.verdicts if v.metric.startswith("fold ")]
    assert len(folds) == 2 and all(v.deviation < 1e-3 for v in folds)  # measured 3e-5
    assert r.details["joint_deg_linear"] < 0.1  # the linear regime: 1 % of the length


def test_the_forced_regimes_joints_bound_the_linear_peak(lab):
    """The regimes' joints by the linear steady peak they give (the steady state at the
    returned angle, computed again): on the laboratory 1 deg (its peak 0.22 of the length,
    under the quarter) and the joint of a 1 % peak; on a lightly damped drawn rod, whose
    peak at 1 deg is 0.45 of the length, the joint of a quarter. To 5 %: the response at
    the fixed speed is proportional to the joint angle only to O(angle^2 / zeta) (the
    resonance moves by O(angle^2), its width is zeta; measured 0.8 % on the laboratory, 3.7 %
    on the rod)."""
    import shafts

    from comparisons import points
    from comparisons.checks.forced import LINEAR_REGIME, NONLINEAR_REGIME, _joint, regime_joints
    from comparisons.machines import about_the_axis
    from reduced_models import RigidLinear
    from reduced_models.steady import steady_state
    from ujoint.cases import parse_case

    rod = parse_case(shafts.case_text(
        "rod", "drawn", 0.3, 0.0006, 0.0, 7e10, 2700.0,
        (0.053553444837424254, 0.0214213779349697, 4.043912731837313e-06, 2.5575949783119233e-06),
        (2.0, 0.0), 2.0, 0.0015, 0.003), source="<rod>")

    def peak_share(case, centre, g, deg):
        m = RigidLinear(about_the_axis(_joint(case, deg)))
        return steady_state(m, centre, g).amplitudes["displacement"] / case.length

    for case, nl_is_one in ((lab, True), (rod, False)):
        g = points.forced_points(case)[0]
        centre = points.resonance_speed(RigidLinear(case), 1)
        deg_lin, deg_nl = regime_joints(case, centre, g)
        assert peak_share(case, centre, g, deg_lin) == pytest.approx(LINEAR_REGIME, rel=0.05)
        if nl_is_one:
            assert deg_nl == 1.0 and peak_share(case, centre, g, 1.0) < NONLINEAR_REGIME
        else:
            assert deg_nl < 0.6 and peak_share(case, centre, g, deg_nl) == pytest.approx(
                NONLINEAR_REGIME, rel=0.05)
    assert peak_share(rod, centre, g, 1.0) > NONLINEAR_REGIME  # the rule applies: 0.45


def _branch(nu_peak, amp_peak, folds=()):
    """A synthetic branch: a Lorentzian resonance curve peaking at (nu_peak, amp_peak)."""
    from ujoint.steady import BranchResult

    nus = np.linspace(0.95 * nu_peak, 1.05 * nu_peak, 41)
    amp = amp_peak / (1 + ((nus - nu_peak) / (0.003 * nu_peak)) ** 2)
    return BranchResult(case="c", model="m", param="nu", nu=0.0, gamma=2e-4, values=nus,
                        states=np.zeros((41, 4)),
                        amplitude={"displacement": amp, "gamma": amp, "beta": amp},
                        multipliers=np.full((41, 4), 0.9 + 0j),
                        bifurcations=[{"kind": "fold", "param": f, "index": 0,
                                       "displacement": 0.0} for f in folds],
                        stop="reached the end")


def test_forced_branch_verdicts_can_fail():
    """The curve comparison's verdicts on synthetic branches: equal curves pass; a peak
    0.2 % off in nu fails the 0.1 % speed verdict, 3 % off in amplitude the 2 % one, a fold
    0.6 % off the 0.5 % fold verdict, a missing fold the fold count."""
    from comparisons.checks.forced import _regime_verdicts

    ref = _branch(0.06, 0.1, folds=(0.0592, 0.0598))

    def failed(b):
        vs = _regime_verdicts("r", {"ref": ref, "m": b}, "ref", ["m"], folds=True)
        return sorted(v.metric.split(",")[0] for v in vs if not v.passed)

    assert failed(_branch(0.06, 0.1, folds=(0.0592, 0.0598))) == []
    assert failed(_branch(0.06 * 1.002, 0.1, folds=(0.0592, 0.0598))) == ["peak nu"]
    assert failed(_branch(0.06, 0.103, folds=(0.0592, 0.0598))) == ["peak displacement"]
    assert failed(_branch(0.06, 0.1, folds=(0.0592 * 1.006, 0.0598))) == ["fold 1 nu"]
    assert failed(_branch(0.06, 0.1, folds=(0.0592,))) == ["folds"]


def test_flutter_check(lab, out):
    r = run_check("flutter", lab, out, quick=True)
    assert r.passed, [v.describe() for v in r.verdicts]
    assert r.verdicts[0].tolerance == 0.05
    # the corners by magnitude against Floquet, by exudyn-rigid's own multipliers: no sign test
    assert "same_sign" not in {v.comparison for v in r.verdicts}
    corners = [v for v in r.verdicts if "corner" in v.metric and v.counts]
    assert len(corners) == 4 and all(v.comparison == "abs" for v in corners)
    assert all(v.tolerance >= max(0.05 * abs(v.reference), 1e-3) - 1e-12 for v in corners)


@pytest.mark.slow  # 45 s; its comparisons are tests/test_orbit.py's, here assembled as verdicts
def test_angled_joint_check(lab, out):
    """Each model about its own steady motion at the laboratory's 10/10 deg joint: under the
    case's (the paper's) law eqs 19-20 and exudyn-rigid agree with the exact joint, and under
    each other law exudyn-rigid agrees with the exact joint under the same law; eq 21 is set
    beside, not counted."""
    r = run_check("angled-joint", lab, out, quick=True)
    assert r.passed, [v.describe() for v in r.verdicts]
    assert {v.tolerance for v in r.verdicts if v.counts} == {5e-4}
    assert all(v.deviation < 1e-4 for v in r.verdicts if v.counts)  # measured <= 1e-5
    laws = {k for k in r.machines if k.startswith("load law")}
    assert laws == {"load law nominal-power", "load law constant", "load law measured-power"}
    for k in laws:
        assert r.machines[k]["idealization"]["load_law"] == k.split()[-1]
    beside = r.beside_verdicts
    assert beside and not r.paper_verdicts and not any(v.counts for v in beside)
    assert r.status == "pass" and (out / r.figure).stat().st_size > 0


def test_angled_joint_not_applicable_to_a_straight_joint(lab, out):
    r = run_check("angled-joint", lab.replace(alpha0=0.0, delta0=0.0), out, quick=True)
    assert r.status == "not applicable" and "straight" in r.reason


def test_a_mixed_comparison_is_refused(lab):
    """Two models of different idealizations are never set side by side: the helper every
    check builds its comparisons with refuses them, naming the field; only a field shown to
    be equivalent for the comparison (the bearing law about a straight joint's axis) may
    differ, and the record says so."""
    from comparisons.validate import about_the_axis, machine
    from multibody import make_model
    from reduced_models import RigidLinear
    from ujoint.idealization import MixedComparison

    other = make_model("exudyn-rigid", lab.with_idealization(load_law="constant"))
    with pytest.raises(MixedComparison, match="load_law: 'driving-torque' against 'constant'"):
        machine(RigidLinear(lab), other)
    m = machine(RigidLinear(lab), make_model("exudyn-rigid", about_the_axis(lab)),
                equivalent=("bearing",))
    assert m["idealization"]["bearing"] == "moving-axes / fixed-axes (equivalent here)"
    with pytest.raises(MixedComparison, match="bearing"):
        machine(RigidLinear(lab), make_model("exudyn-rigid", about_the_axis(lab)))


def test_forced_not_applicable_to_a_straight_joint(lab, out):
    r = run_check("forced", lab.replace(alpha0=0.0, delta0=0.0), out, quick=True)
    assert r.status == "not applicable" and "straight" in r.reason


def test_cli_writes_report_and_json(tmp_path):
    p = subprocess.run([sys.executable, "-m", "ujoint", "validate", "--quick", "--thorough",
                        "--only", "kinematics", "--only", "frequencies", "--case", "lab",
                        "--case", "automotive", "--out", str(tmp_path)], capture_output=True,
                       text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    doc = json.loads((tmp_path / "results.json").read_text())
    assert doc["schema"] == "ujoint.validate/3"
    assert doc["quick"] is True and doc["thorough"] is True
    assert [(d["name"], d["case"], d["status"]) for d in doc["checks"]] == [
        ("kinematics", "laboratory", "pass"), ("frequencies", "laboratory", "pass"),
        ("kinematics", "automotive", "pass"), ("frequencies", "automotive", "pass")]
    assert doc["summary"] == {"pass": 4, "fail": 0, "error": 0, "not applicable": 0}
    for d in doc["checks"]:
        assert {"name", "case", "status", "verdicts", "paper", "key_figure", "metrics"} <= set(d)
    text = (tmp_path / "report.md").read_text()
    assert text.startswith("# Cross-validation report (quick; thorough")
    first = text.split("\n## ")[0]  # the summary screen: every check, its verdict
    # the idealization of each case heads the report, and each check states its machines
    assert "Idealization of **laboratory**" in first and "load_law driving-torque" in first
    assert "Machine of at rest, unloaded" in text
    assert "| kinematics | laboratory | pass |" in first
    assert "| kinematics | automotive | pass |" in first
    assert "![kinematics]" in text
    assert "4 of 4 checks passed" in p.stdout


def test_cli_unknown_check_is_one_line_exit_2(tmp_path):
    p = subprocess.run([sys.executable, "-m", "ujoint", "validate", "--only", "nonsense",
                        "--out", str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "unknown check 'nonsense'" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


def test_every_check_states_its_tolerance():
    """Each check has its rows in the one tolerance table (with why), and every row belongs
    to a check: a tolerance is never an inline number of a check alone."""
    from comparisons.tolerances import TOLERANCES

    tabled = {t.check for t in TOLERANCES.values()}
    assert tabled <= set(CHECKS)
    assert set(CHECKS) <= tabled, set(CHECKS) - tabled
    assert all(t.why.strip() for t in TOLERANCES.values())


def test_pair_verdict_fails_where_it_should():
    """The beam-pair verdict on synthetic numbers: within 5 % passes, 6 % fails, the
    resolution floor only widens small rates, a failed run or a round-off pair never passes."""
    from comparisons.validate import pair_verdict

    assert pair_verdict(1.32, 1.36, 0.019) == (pytest.approx(0.066), True)
    assert pair_verdict(1.32, 1.32 * 1.06, 0.019)[1] is False
    assert pair_verdict(1.32, 1.32 * 0.94, 0.019)[1] is False
    assert pair_verdict(0.005, 0.02, 0.019)[1] is True      # inside the resolution
    assert pair_verdict(0.005, 0.03, 0.019)[1] is False
    assert pair_verdict(1.32, None, 0.019)[1] is False      # the run failed
    assert pair_verdict(1.32, float("inf"), 0.019)[1] is False
    assert pair_verdict(1.32, 1.32, 0.019, roundoff=True)[1] is False
    # a net rate near zero is judged on the scale of the terms it is the difference of:
    # the automotive tube's first bending pair at zone I, Gamma = 5e-5: flexible -0.0714 /s,
    # its rate without torque -0.394 /s; the beam's multipliers -0.0565 pass (tolerance
    # 0.0197), a rate 0.025 off does not, and without the scale 5 % of 0.0714 would refuse both
    assert pair_verdict(-0.0714, -0.0565, 0.0, scale=-0.394) == (pytest.approx(0.0197), True)
    assert pair_verdict(-0.0714, -0.0714 + 0.025, 0.0, scale=-0.394)[1] is False
    assert pair_verdict(-0.0714, -0.0565, 0.0)[1] is False
    assert pair_verdict(1.32, 1.32 * 1.06, 0.0, scale=0.1)[1] is False  # scale only widens


def test_results_json_is_strict():
    """results.json must parse with a strict parser: no Infinity or NaN (null instead)."""
    import numpy as np

    from ujoint.results import strict_json

    doc = json.dumps(strict_json({"a": float("inf"), "b": [np.float64("nan"), np.int64(3)],
                                  "c": np.array([1.0, np.inf]), "d": (1, 2.5)}, fallback=str),
                     allow_nan=False)
    assert json.loads(doc) == {"a": None, "b": [None, 3], "c": [1.0, None], "d": [1, 2.5]}


def test_cli_progress_lines_without_a_terminal(tmp_path):
    """Captured (not a terminal) stdout still gets a start and an end line per check, with
    the time; --quiet leaves only the summary."""
    args = [sys.executable, "-m", "ujoint", "validate", "--quick", "--only", "kinematics",
            "--out", str(tmp_path)]
    p = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    lines = p.stdout.splitlines()
    assert any("kinematics on laboratory ..." in x for x in lines)
    assert any("kinematics on laboratory: pass (" in x and " s)" in x for x in lines)
    q = subprocess.run(args + ["--quiet"], capture_output=True, text=True, timeout=600)
    assert len(q.stdout.strip().splitlines()) == 1 and "checks passed" in q.stdout


def test_beam_fits_are_set_beside_the_beams_own_multipliers():
    """A time-response fit is a measurement: where the beam's multipliers exist, the fit is
    not counted, and one that disagrees with them is named a measurement failure of the fit
    (the automotive tube's bearing pair at zone I: fit 5.50 /s, multipliers 1.822, flexible
    1.823); where the multipliers are missing, the fit still counts."""
    from comparisons import verdicts as V
    from comparisons.checks.growth import _fits_beside

    def fit(value, ref):
        return {"tolerance": 0.09, "verdict": V.absolute("zone I, bearing pair: exudyn-beam",
                                                         value, ref, 0.09, "flexible")}

    rows = {"zone I, bearing pair": fit(5.50, 1.823), "zone I, bending pair 1": fit(1.30, 1.25),
            "zone I, bending pair 2": fit(1.60, 1.54)}
    floquet = {"zone I, bearing pair (Floquet)": {"beam": 1.822},
               "zone I, bending pair 1 (Floquet)": {"beam": 1.28},
               "zone I, bending pair 2 (Floquet)": {"beam": None}}
    _fits_beside(rows, floquet)
    bad, good, alone = (rows[k]["verdict"] for k in rows)
    assert bad.beside and not bad.counts and "measurement failure of the fit" in bad.metric
    assert good.beside and "measurement failure" not in good.metric
    assert alone.counts and not alone.beside


def test_checks_side_by_side_write_what_they_write_one_after_the_other(tmp_path):
    """validate's two lanes (two workers) against one after the other (one worker): the
    same results.json but for the seconds, in the plan's order (a not-applicable check
    among them), whatever order the checks finished in."""
    from comparisons.validate import run_suite
    from ujoint import config
    from ujoint.cases import load_case

    only = ["frequencies", "driveline-kinematics", "kinematics"]
    docs, lines = [], []
    for workers in (2, 1):
        with config.settings(workers=workers, cache=False):
            run_suite([load_case("lab")], tmp_path / str(workers), only=only,
                      progress=lines.append)
        doc = json.loads((tmp_path / str(workers) / "results.json").read_text())
        for c in doc["checks"]:
            c.pop("seconds"), c.pop("work")
        docs.append(doc)
    assert [c["name"] for c in docs[0]["checks"]] == only
    assert [c["status"] for c in docs[0]["checks"]] == ["pass", "not applicable", "pass"]
    assert docs[0] == docs[1]
    assert sum("kinematics on laboratory ..." in x for x in lines) == 2
