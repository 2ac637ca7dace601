"""The driveline checks of ``ujoint validate``: their references against closed forms, and
their verdicts shown to fail where they should (the models' multipliers replaced by
cheap stand-ins, so that no Exudyn or shooting run is needed here; the whole checks run in
``ujoint validate --case propshaft-z``)."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.optimize import brentq
from scipy.special import mathieu_a, mathieu_b

from comparisons.check import checks_for
from comparisons.checks.driveline import common
from comparisons.checks.driveline import flutter as flutter_check
from comparisons.checks.driveline.frequencies import continuous_frequencies
from comparisons.checks.driveline.residual import closed_form, fluctuation_of
from comparisons.suite import plan, run_check
from ujoint.cases import load_case
from ujoint.driveline import Joint
from ujoint.driveline_case import load_driveline, parse_driveline
from ujoint.models import EXUDYN_TORSION, TORSION, TORSION_EXACT
from ujoint.zone_scan import principal_zone

ROD = """
name = "rod"
description = "a uniform rod on its own bearings"
[[joint]]
angle_deg = 0.0
[[shaft]]
name = "rod"
length = 1.2
youngs_modulus = 2.0e11
density = 7800.0
outer_radius = 0.03
inner_radius = 0.0
support = "rigid"
[operating_range]
rpm_max = 3000.0
"""


def test_a_driveline_derives_its_own_checks_and_a_joint_its_own():
    d, lab = load_driveline("propshaft-z"), load_case("lab")
    assert checks_for(d) == ["driveline-kinematics", "driveline-residual", "driveline-frequencies",
                             "driveline-growth", "driveline-zones", "driveline-flutter",
                             "driveline-combination"]
    assert not any(n.startswith("driveline-") for n in checks_for(lab))
    items = plan([d], ["frequencies", "driveline-residual"])
    why = {n: w for n, _, w in items}
    assert why["driveline-residual"] is None
    assert "single-joint" in why["frequencies"]


def test_the_continuous_reference_is_the_rod_of_the_textbook():
    """One uniform shaft, source-fixed: free at the far end, omega_n = (2n - 1) pi c / 2 l;
    with an inertia J_L there, x tan x = I_rod / J_L (x = omega l / c)."""
    d = parse_driveline(ROD + '[load]\nkind = "inertia"\ninertia = 1e-9\n', "rod.toml")
    s = d.shafts[0]
    c = math.sqrt(s.torsional_spring * s.length ** 2 / s.polar_inertia)  # sqrt(G / rho)
    w = continuous_frequencies(d, 6.0 * math.pi * c / s.length)
    free = [(2 * n - 1) * math.pi * c / (2 * s.length) for n in (1, 2, 3)]
    assert np.allclose(w[:3], free, rtol=1e-6)
    d = parse_driveline(ROD + '[load]\nkind = "inertia"\ninertia = 0.5\n', "rod.toml")
    ratio = s.polar_inertia / 0.5
    x = [brentq(lambda x: x * math.tan(x) - ratio, k * math.pi + 1e-9, k * math.pi + math.pi / 2 - 1e-9)
         for k in (0, 1)]
    w = continuous_frequencies(d, 2.0 * math.pi * c / s.length)
    assert np.allclose(w[:2], np.array(x) * c / s.length, rtol=1e-9)


def _mathieu_multipliers(q):
    """x'' + (a - 2 q cos 2 t) x = 0 over its period pi, ``a`` standing for the speed."""
    def mu(a):
        f = lambda t, y: [y[1], -(a - 2 * q * math.cos(2 * t)) * y[0]]  # noqa: E731
        cols = [solve_ivp(f, (0, math.pi), e, rtol=1e-12, atol=1e-14).y[:, -1]
                for e in ([1.0, 0.0], [0.0, 1.0])]
        return np.linalg.eigvals(np.array(cols).T)
    return mu


def test_the_principal_zone_is_mathieus():
    """principal_zone on Mathieu's equation: the first zone lies between b_1(q) and a_1(q)
    (scipy.special), found from a bracket about a = 1."""
    q = 0.05
    z = principal_zone(_mathieu_multipliers(q), 1.0, 0.2, xtol=1e-11, tolerance=1e-9)
    assert z["found"] and z["unstable"]
    assert abs(z["lo"] - mathieu_b(1, q)) < 1e-7
    assert abs(z["hi"] - mathieu_a(1, q)) < 1e-7


def test_the_principal_zones_growth_is_its_own_pairs():
    """Beside the Mathieu pair, another mode's larger multiplier (1.5, at angle 0.3): the
    zone's edges and its growth are the pair's, as without it."""
    q = 0.05
    mu = _mathieu_multipliers(q)
    alone = principal_zone(mu, 1.0, 0.2, xtol=1e-11, tolerance=1e-9)
    other = principal_zone(lambda a: np.append(mu(a), 1.5 * np.exp(0.3j)), 1.0, 0.2,
                           xtol=1e-11, tolerance=1e-9)
    assert other["radius"] == pytest.approx(alone["radius"], abs=1e-12)
    assert other["radius"] < 1.5 and abs(other["lo"] - mathieu_b(1, q)) < 1e-7


def test_the_closed_form_residual_is_the_one_joints_relation():
    """The composed closed form: one joint's fluctuation 1 / cos b - cos b; a Z in phase
    constant; unequal angles the one joint of cos b_e = cos b1 / cos b2."""
    b1, b2 = math.radians(8.0), math.radians(5.0)
    one = parse_driveline(ROD.replace("angle_deg = 0.0", "angle_deg = 8.0"), "one.toml")
    f = fluctuation_of(closed_form(one))["fluctuation"]
    assert abs(f - (1 / math.cos(b1) - math.cos(b1))) < 1e-12
    z = load_driveline("propshaft-z")
    assert fluctuation_of(closed_form(z))["fluctuation"] < 1e-14
    two = z.__class__(z.name, z.description, (Joint(b1, 0.0), Joint(b2, math.pi)), z.shafts,
                      z.rpm_max, z.source, z.driver, z.load)
    be = math.acos(math.cos(b1) / math.cos(b2))
    assert abs(fluctuation_of(closed_form(two))["fluctuation"]
               - (1 / math.cos(be) - math.cos(be))) < 1e-9
    compound = z.__class__(z.name, z.description, (Joint(b1, 0.0), Joint(b2, 1.0)), z.shafts,
                           z.rpm_max, z.source, z.driver, z.load)
    assert closed_form(compound) is None


def test_a_users_pytest_takes_a_driveline_check(tmp_path):
    """comparisons.testing.assert_check on a driveline by name; a single-joint check there
    is not applicable (skipped under pytest, else an AssertionError saying why)."""
    from comparisons.testing import assert_check

    assert assert_check("driveline-residual", "propshaft-phase-error", out=tmp_path).passed
    with pytest.raises(AssertionError, match="not applicable"):
        assert_check("frequencies", "propshaft-phase-error", out=tmp_path,
                     skip_not_applicable=False)


def test_the_residual_check_fails_on_a_wrong_chain(tmp_path, monkeypatch):
    """The check passes on the phase-error shaft and fails when the exact chain's
    fluctuation is off by 2e-6 (twice the tolerance)."""
    from ujoint import driveline

    d = load_driveline("propshaft-phase-error")
    assert run_check("driveline-residual", d, tmp_path).passed
    real = driveline.Chain.fluctuation

    def off(self, *a, **k):
        r = real(self, *a, **k)
        return {**r, "fluctuation": r["fluctuation"] + 2e-6}

    monkeypatch.setattr(driveline.Chain, "fluctuation", off)
    assert run_check("driveline-residual", d, tmp_path).status == "fail"


@pytest.fixture
def linear_everywhere(monkeypatch):
    """Every family's multipliers replaced by the linear model's (cheap), and the caches
    cleared; ``spoil(name, f)`` then changes one family's."""
    from reduced_models.stability import floquet

    spoilt = {}

    def fake(name, case, nu, gamma, steps=None, tiny=None):
        mu = np.ravel(floquet(common.model(TORSION, case), nu, gamma).multipliers)
        return spoilt[name](nu, mu) if name in spoilt else mu

    for f in (common.multipliers, common.zone, common.model):
        f.cache_clear()
    monkeypatch.setattr(common, "multipliers", fake)
    yield spoilt.__setitem__
    for f in (common.zone, common.model):
        f.cache_clear()


def test_the_zone_check_sees_a_shifted_multibody_zone(tmp_path, linear_everywhere, monkeypatch):
    """Every family's multipliers the linear model's, the multibody chain's at a speed 2e-3
    higher (its zones 2e-3 low): each of its edges fails the 1e-3 tolerance while the
    linear model's, against the same stand-in for the exact chain, pass where it places
    the zone."""
    real = common.multipliers  # the fixture's stand-in

    def shifted(name, case, nu, gamma, steps=None, tiny=None):
        return real(TORSION, case, nu * (1 + 2e-3) if name == EXUDYN_TORSION else nu, gamma)

    monkeypatch.setattr(common, "multipliers", shifted)
    # quick: without the step and inertia extrapolation (three more multibody zones)
    r = run_check("driveline-zones", load_driveline("propshaft-phase-error"), tmp_path, quick=True)
    assert r.details["convergence"].get("skipped") == "--quick"
    mb = [v for v in r.verdicts if f": {EXUDYN_TORSION}'s" in v.metric and "edge" in v.metric]
    lin = [v for v in r.verdicts if f": {TORSION}'s" in v.metric and "edge" in v.metric and v.counts]
    assert r.status == "fail" and mb and not any(v.passed for v in mb)
    assert lin and all(v.passed for v in lin)


def test_the_flutter_check_sees_growth_off_the_zones(tmp_path, linear_everywhere):
    """A family whose multipliers grow by 1e-5 a period off the zones fails the check."""
    d = load_driveline("propshaft-phase-error")
    assert run_check("driveline-flutter", d, tmp_path).passed
    linear_everywhere(TORSION_EXACT, lambda nu, mu: mu * (1 + 1e-5))
    r = run_check("driveline-flutter", d, tmp_path)
    bad = [v for v in r.verdicts if TORSION_EXACT in v.metric and v.counts]
    assert r.status == "fail" and not bad[0].passed


def test_the_box_points_avoid_the_zones():
    d = load_driveline("propshaft-z")
    from reduced_models.frequencies import natural_frequencies

    nu_n = natural_frequencies(common.model(TORSION, d)).nu_n
    for nu, _ in flutter_check.box_points(d):
        assert np.all(np.abs(nu / np.concatenate([nu_n, nu_n / 2]) - 1) >= flutter_check.CLEARANCE)


def test_validate_runs_a_driveline_from_the_command_line(tmp_path):
    """``ujoint validate --case <driveline>`` loads the driveline as itself, answers the
    design question on its torsion (the phase-error shaft's first torsional mode, undamped,
    has an open principal zone at 1169 rpm: the box is not stable, and the report says which
    zone), runs the checks named and exits 0 when they pass; a single-joint check named on a
    driveline is not applicable, and nothing applicable is one line, exit 2."""
    import json
    import subprocess
    import sys

    run = [sys.executable, "-m", "ujoint", "validate", "--case", "propshaft-phase-error",
           "--quiet", "--out", str(tmp_path)]
    p = subprocess.run(run + ["--only", "driveline-residual", "--only", "frequencies"],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    doc = json.loads((tmp_path / "results.json").read_text())
    status = {c["name"]: c["status"] for c in doc["checks"]}
    assert status == {"driveline-residual": "pass", "frequencies": "not applicable"}
    sf = doc["safety"]["propshaft-phase-error"]
    assert not sf["stable"] and sf["worst"]["zone"]["modes"] == [0]
    assert abs(sf["worst"]["rpm"] - 1169) < 5
    assert "torsional mode 1 principal zone" in (tmp_path / "report.md").read_text()
    p = subprocess.run(run + ["--only", "frequencies"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 2 and len(p.stderr.strip().splitlines()) == 1


@pytest.mark.slow  # about 13 minutes: every driveline check on the Z propeller shaft
def test_the_driveline_report_is_what_validate_writes(tmp_path):
    """docs/validate/propshaft-z/report.md is ``ujoint validate --case propshaft-z``'s
    report, regenerated here (the command in docs/validate.md); a result that moves fails."""
    from pathlib import Path

    from test_docs import same_but_last_digits

    from comparisons.suite import run_suite

    run_suite([load_driveline("propshaft-z")], tmp_path, progress=lambda *_: None)
    page = Path(__file__).resolve().parents[1] / "docs" / "validate" / "propshaft-z" / "report.md"
    assert same_but_last_digits(page.read_text(), (tmp_path / "report.md").read_text()) == []


def _reduced_as_multibody(monkeypatch, stretch: float):
    """The multibody driveline's multipliers replaced by the reduced model's at the speed
    times ``stretch`` (its frequencies then appear ``1 / stretch`` of the reduced ones')."""
    from types import SimpleNamespace

    import multibody.driveline_lateral as mdl
    from reduced_models.multipliers import multipliers
    from ujoint import models

    def fake(model, nu, gamma, revolutions=None, kick=None):
        m = models.make("driveline-lateral", model.case, segments=1)
        r = multipliers(m, nu * stretch, gamma)
        mu, at_rest = np.ravel(r.multipliers), np.ravel(r.mode_nu_n)
        o = np.argsort(-np.abs(mu))
        # the multipliers whose dominant at-rest mode is the FE shaft's bending
        shaft = np.concatenate([sp.nu_n for sp in m.spans])
        bending = np.min(np.abs(at_rest[:, None] / shaft[None] - 1.0), axis=1) < 1e-3
        return SimpleNamespace(nu=nu, multipliers=mu[o], error_estimate=0.0,
                               mode_share=bending[o].astype(float),
                               growth_per_revolution=2.0 * np.log(np.abs(mu[o])))

    monkeypatch.setattr(mdl, "multipliers", fake)


@pytest.mark.parametrize("stretch, passes", [(1.0, True), (1.02, False)])
def test_the_combination_check_sees_a_zone_two_percent_off(tmp_path, monkeypatch, stretch, passes):
    """With the reduced model's multipliers standing in for the multibody driveline's the
    combination check passes (its zone's centre from the frequencies it identifies 1 % below
    the zone within 1e-4 of the reduced one's); with them 2 % off in speed (the multibody
    frequencies 2 % low) its centre verdict fails."""
    _reduced_as_multibody(monkeypatch, stretch)
    r = run_check("driveline-combination", load_driveline("propshaft-z"), tmp_path, quick=True)
    assert r.passed is passes
    failed = [v.metric for v in r.verdicts if v.counts and not v.passed]
    centre = "the zone's centre: multibody against reduced"
    assert (centre in failed) is not passes and (failed == []) is passes
    c = next(v for v in r.verdicts if v.metric == centre)
    assert abs(c.value / c.reference - 1.0) < (1e-4 if passes else 0.03)
    assert r.metrics["reduced"]["label"] == "(nu1+nu3)/2"


def test_the_combination_check_is_not_for_a_driveline_that_does_not_bend(tmp_path):
    from comparisons.checks.driveline.combination import applies
    from comparisons.points import NotApplicable

    d = parse_driveline(ROD + '[load]\nkind = "inertia"\ninertia = 0.5\n', "rod.toml")
    with pytest.raises(NotApplicable, match="held by two crosses"):
        applies(d)
