"""Holdout-style: the suite on drivelines nobody tuned it for.

Hypothesis draws physically plausible cases (shaft length, radii, modulus, density, spring
and damper values, joint angles, operating range); ``validate --quick`` must run at least
four checks (five in the slow tier) on each without crashing, and the rigid models (reduced and Exudyn) must agree.
Derandomized, so that every run sees the same cases. Both tests are in the slow tier
(``pytest -m slow``): one case with the four checks that take seconds, and five cases with
zone-edge and forced added; CI's share of drawn shafts is tests/test_extreme_shafts.py.
"""

import math

import pytest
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
    area, moment = math.pi * (ro**2 - ri**2), math.pi / 4 * (ro**4 - ri**4)
    omega0 = (math.pi / length) ** 2 * math.sqrt(E * moment / (rho * area))
    J = rho * area * length**3 / 3
    ky = nu_y**2 * J * omega0**2 / length**2
    kx = ratio * ky
    # c for damping ratio zeta on each rigid mode (Case.with_damping_ratio's relation)
    scale = J * omega0 / length**2
    cx = 2 * zeta * math.sqrt(kx * length**2 / (J * omega0**2)) * scale
    cy = 2 * zeta * math.sqrt(ky * length**2 / (J * omega0**2)) * scale
    a0, d0 = draw(st.floats(2.0, 15.0)), draw(st.floats(0.0, 15.0))
    gmax = draw(st.floats(0.0015, 0.003))
    return f"""
name = "holdout"
description = "drawn by hypothesis"
[shaft]
length = {length!r}
youngs_modulus = {E!r}
density = {rho!r}
outer_radius = {ro!r}
inner_radius = {ri!r}
[bearing]
kx = {kx!r}
ky = {ky!r}
cx = {cx!r}
cy = {cy!r}
[joint]
alpha0_deg = {a0!r}
delta0_deg = {d0!r}
[operating_range]
nu_max = 2.0
gamma_max = {gmax!r}
gamma_yield = {2 * gmax!r}
"""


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
