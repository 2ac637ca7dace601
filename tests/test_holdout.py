"""Holdout-style: the suite on drivelines nobody tuned it for.

Hypothesis draws physically plausible cases (shaft length, radii, modulus, density, spring
and damper values, joint angles, operating range); ``validate --quick`` must run at least
four checks (five in the slow tier) on each without crashing, and the rigid models (reduced and Exudyn) must agree.
Derandomized, so that every run sees the same cases. Both tests are in the slow tier
(``pytest -m slow``): one case with the four checks that take seconds, and five cases with
zone-edge and forced added; CI's share of drawn shafts is tests/test_extreme_shafts.py.
"""


import pytest
import shafts
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from comparisons.validate import run_suite
from ujoint.cases import parse_case

# every check but the slowest (nonlinear, which needs the principal nu1 zone that
# zone-edge needs too): at least five apply to any drawn case, since a drawn joint is never
# straight (forced applies) even where the first zones merge into one band
ONLY = ["frequencies", "kinematics", "growth", "zone-edge", "forced", "flutter"]
# the fast tier's share: the checks that take seconds, not minutes, on a drawn case
FAST = ["frequencies", "kinematics", "growth", "flutter"]


@st.composite
def drivelines(draw):
    length = draw(st.floats(0.3, 1.2))
    ro = draw(st.floats(0.002, 0.01)) * length  # slender: R / l in 0.002..0.01
    ri = draw(st.sampled_from([0.0, 0.5, 0.8])) * ro
    E = draw(st.floats(7e10, 2.1e11))
    rho = draw(st.floats(2700.0, 7900.0))
    # springs for rigid frequencies nu_y in 0.05..0.09 of Omega0, kx / ky in 2.5..4
    nu_y = draw(st.floats(0.05, 0.09))
    ratio = draw(st.floats(2.5, 4.0))
    zeta = draw(st.floats(5e-4, 2e-3))
    kx, ky, cx, cy, _, _ = shafts.bearings(length, ro, ri, E, rho, nu_y, ratio, zeta)
    a0, d0 = draw(st.floats(2.0, 15.0)), draw(st.floats(0.0, 15.0))
    gmax = draw(st.floats(0.0015, 0.003))
    return shafts.case_text("holdout", "drawn by hypothesis", length, ro, ri, E, rho,
                            (kx, ky, cx, cy), (a0, d0), 2.0, gmax, 2 * gmax)


# no shrinking: each example costs minutes, and the failing case is saved beside its report
_DRAWN = dict(deadline=None, derandomize=True, database=None, phases=[Phase.explicit, Phase.generate],
              suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])


# four minutes on a fresh machine: the slow tier; CI's share of drawn shafts is
# tests/test_extreme_shafts.py (every model on the family's corners)
@pytest.mark.slow
@settings(max_examples=1, **_DRAWN)
@given(text=drivelines())
def test_quick_suite_on_drawn_drivelines(text, tmp_path_factory):
    _quick_suite(text, tmp_path_factory, FAST, 4)


@pytest.mark.slow
@settings(max_examples=5, **_DRAWN)
@given(text=drivelines())
def test_quick_suite_on_more_drawn_drivelines(text, tmp_path_factory):
    _quick_suite(text, tmp_path_factory, ONLY, 5)


def _quick_suite(text, tmp_path_factory, only, at_least):
    case = parse_case(text, source="<hypothesis>")
    out = tmp_path_factory.mktemp("holdout")
    (out / "case.toml").write_text(text)
    res = run_suite([case], out, quick=True, only=only, progress=lambda s: None)
    ran = [r for r in res if r.status in ("pass", "fail")]
    assert not [r for r in res if r.status == "error"], [r.reason for r in res]
    assert len(ran) >= at_least, [(r.name, r.status, r.reason) for r in res]
    bad = [v.describe() for r in ran for v in r.verdicts if v.counts and not v.passed]
    assert not bad, (text, bad)
    assert (out / "report.md").exists() and (out / "results.json").exists()
    summary = (out / "report.md").read_text().split("\n## ")[0]
    rows = [line for line in summary.splitlines() if line.startswith("| ") and "---" not in line][1:]
    assert rows and all(line.rstrip().endswith("| - |") for line in rows)  # no paper column
