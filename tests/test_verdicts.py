"""Verdicts on synthetic numbers: each comparison fails where it should, a failed run never
passes, the zone-edge search finds edges it was not told, and an empty plan is an error."""

import math

import pytest

from comparisons import verdicts as V
from comparisons.checks.zone_edge import EDGE_TOLERANCE
from comparisons.validate import CheckResult, bisect_edges, plan, run_check
from ujoint.errors import InputError


def test_relative_verdict():
    assert V.rel("f", 1.009, 1.0, 0.01).passed
    assert not V.rel("f", 1.011, 1.0, 0.01).passed
    assert not V.rel("f", 0.989, 1.0, 0.01).passed
    assert V.rel("f", -0.0995, -0.1, 0.01).passed  # relative to |reference|


def test_absolute_verdict_an_edge_1_8e_3_off_fails():
    edge = 0.0639139
    assert V.absolute("edge", edge + 0.5 * EDGE_TOLERANCE, edge, EDGE_TOLERANCE).passed
    assert not V.absolute("edge", edge + 1.8e-3, edge, EDGE_TOLERANCE).passed
    assert not V.absolute("edge", edge - 1.8e-3, edge, EDGE_TOLERANCE).passed
    assert EDGE_TOLERANCE < 1.8e-3  # the check's own tolerance would catch it


@pytest.mark.parametrize("bad", [None, math.inf, -math.inf, math.nan])
def test_a_missing_or_infinite_value_is_a_model_failure(bad):
    for v in (V.rel("g", bad, 0.05, 0.05), V.absolute("g", bad, 0.05, 1.0),
              V.at_most("g", bad, 0.0), V.at_least("g", bad, 100.0),
              V.same_sign("g", bad, 0.05)):
        assert not v.passed and v.model_failure
        assert "model failure" in v.describe()


def test_a_failed_run_never_counts_as_unstable_agrees():
    """The old harness turned a run that outgrew its sanity bound into growth = +inf, which
    'agreed' with any unstable Floquet point."""
    assert V.same_sign("corner", 0.3, 0.02).passed
    assert not V.same_sign("corner", -0.3, 0.02).passed
    assert not V.same_sign("corner", math.inf, 0.02).passed
    v = V.same_sign("corner", None, 0.02, failure="bearing-end displacement beyond the bound")
    assert not v.passed and "beyond the bound" in v.describe()
    # a value with a failure note is a failure too, even if it happens to be right
    assert not V.rel("g", 0.05, 0.05, 0.05, failure="Newton failed").passed


def test_bounds_and_a_reference_that_failed():
    assert V.at_most("decay", -1e-4, 0.0).passed and not V.at_most("decay", 1e-6, 0.0).passed
    assert V.at_least("factor", 150.0, 100.0).passed and not V.at_least("factor", 99.0, 100.0).passed
    v = V.rel("g", 0.05, math.nan, 0.05, "Floquet")
    assert not v.passed and "reference" in v.failure


def test_paper_verdicts_do_not_decide_the_check():
    ok = V.rel("nu_n1", 0.0666, 0.0666, 0.01, "rigid")
    off = V.rel("nu_n1", 0.0666, 0.067, 0.001, "paper", counts=False)
    r = CheckResult(name="x", case="c", models=[], metrics={}, tolerance="1 %", verdicts=[ok, off])
    assert r.passed and r.paper_agrees is False
    r = CheckResult(name="x", case="c", models=[], metrics={}, tolerance="1 %", verdicts=[off])
    assert not r.passed  # no verdict that counts: never a pass


def test_worst_is_the_first_failure_or_the_closest_call():
    a, b = V.rel("a", 1.002, 1.0, 0.01), V.rel("b", 1.008, 1.0, 0.01)
    assert V.worst([a, b]) is b
    c = V.rel("c", 2.0, 1.0, 0.01)
    assert V.worst([a, c, b]) is c


@pytest.mark.parametrize("layout", ["tight once", "constrained", "none"])
def test_a_figure_gets_its_verdict_line_under_any_layout(layout, tmp_path):
    """The forced check lays its figure out once by ``tight_layout`` and then adds the
    verdict line: matplotlib 3.11 leaves a placeholder engine there whose ``set`` raises
    (the main job died on it)."""
    import matplotlib.pyplot as plt

    from comparisons.figures import finish

    fig, axes = plt.subplots(1, 2, constrained_layout=layout == "constrained")
    if layout == "tight once":
        fig.tight_layout()
    r = CheckResult(name="x", case="c", models=[], metrics={}, tolerance="1 %",
                    verdicts=[V.rel("a", 1.002, 1.0, 0.01)])
    finish(axes[0], r, tmp_path, "forced")
    assert r.figure == "forced_c.png" and (tmp_path / r.figure).stat().st_size > 0
    plt.close(fig)


def test_bisection_finds_edges_it_was_not_told():
    lo_edge, hi_edge = 0.06391, 0.06996
    calls = []

    def growth_at(nus):
        calls.append(len(nus))
        return [(nu - lo_edge) * (hi_edge - nu) * 100 for nu in nus]

    inner = 0.0666
    edges, samples, failure = bisect_edges(growth_at, inner, [inner * 0.96, inner * 0.92],
                                           [inner * 1.04, inner * 1.08], xtol=1e-4)
    assert failure is None
    assert edges["lower"] == pytest.approx(lo_edge, abs=2e-5)
    assert edges["upper"] == pytest.approx(hi_edge, abs=2e-5)
    assert calls[0] == 5 and all(n <= 6 for n in calls[1:])  # batches share the cores


def test_bisection_reports_failed_runs_and_bad_starts():
    def failing(nus):
        return [None if nu > 0.068 else (nu - 0.064) * (0.07 - nu) for nu in nus]

    edges, _, failure = bisect_edges(failing, 0.0666, [0.062], [0.072])
    assert edges is None and "failed" in failure

    def stable(nus):
        return [-1e-3 for _ in nus]

    edges, _, failure = bisect_edges(stable, 0.0666, [0.062], [0.072])
    assert edges is None and "no growth" in failure

    def everywhere(nus):
        return [1e-3 for _ in nus]

    edges, _, failure = bisect_edges(everywhere, 0.0666, [0.062], [0.072])
    assert edges is None and "decays" in failure


def test_an_empty_plan_is_an_error(lab):
    straight = lab.replace(alpha0=0.0, delta0=0.0)
    with pytest.raises(InputError, match="no check applies.*forced.*straight"):
        plan([straight], only=["forced"])
    with pytest.raises(InputError, match="unknown check 'nope'"):
        plan([lab], only=["nope"])


def test_a_check_that_cannot_apply_says_why(lab, tmp_path):
    r = run_check("forced", lab.replace(alpha0=0.0, delta0=0.0), tmp_path)
    assert r.status == "not applicable" and not r.passed and not r.failed
    assert "straight" in r.reason


def test_a_decay_of_the_wrong_magnitude_fails(automotive=None):
    """The flutter corner that passed by its sign (issue finding: a fit of -1.089 /rev
    against Floquet -4.55): a growth verdict compares magnitudes, so it fails, and the
    model's own multipliers (-4.5497) pass."""
    from comparisons.checks.common import growth_verdict

    assert not growth_verdict("corner", -1.089, -4.55, 0.05).passed
    assert growth_verdict("corner", -4.5497, -4.55, 0.05).passed
    assert not growth_verdict("stable point", -1.285, -0.973, 0.05).passed
    assert growth_verdict("near neutral", 2e-4, -5e-4, 0.05).passed  # the 1e-3 /rev floor


def test_a_long_check_prints_a_line_at_least_every_period():
    import time

    from comparisons.validate import Heartbeat

    lines = []
    with Heartbeat(lines.append, "[validate 1/1] growth on x", every=0.05):
        time.sleep(0.28)
    assert len(lines) >= 4 and all("still running" in x for x in lines)
    n = len(lines)
    time.sleep(0.12)
    assert len(lines) == n  # stops with the check


def test_the_report_puts_rpm_and_newton_metres_beside_nu_and_gamma():
    """nu and Gamma in the report carry rpm and N m (the laboratory: 2707.9 rpm and
    740 N m per unit, from the case); a range such as "nu = 0.0358..0.0363" (the forced
    check's not-applicable reason on the automotive tube, which crashed the report) is left
    as it is. Markup roles and private helper names are not the reader's business."""
    from comparisons.report import plain, with_units
    from ujoint.cases import load_case

    lab = load_case("lab")
    scales = (lab.rpm(1.0), lab.torque(1.0))
    out = with_units("zone I, nu = 0.066938: Gamma = 0.0008", scales)
    assert f"nu = 0.066938 ({0.066938 * lab.rpm(1.0):.4g} rpm)" in out
    assert f"Gamma = 0.0008 ({lab.torque(0.0008):.3g} N m)" in out
    assert with_units("unstable at nu = 0.0358..0.03629 here", scales) == "unstable at nu = 0.0358..0.03629 here"
    text = plain("See :func:`comparisons.growth.fit` (:func:`_rigid_mode_verdicts`) and ``x``.")
    assert text == "See comparisons.growth.fit and x."
