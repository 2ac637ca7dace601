"""Natural frequencies against closed forms and the paper (section 6)."""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from comparisons import paper
from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.campbell import campbell
from reduced_models.frequencies import natural_frequencies


def eb_frequencies(kappa, n):
    """Exact pinned-spring Euler-Bernoulli frequencies H^2/pi^2 from eq 34 (own root finder)."""
    f = lambda H: H**3 * (np.sin(H) * np.cosh(H) - np.sinh(H) * np.cos(H)) - 2 * kappa * np.sinh(H) * np.sin(H)
    grid = np.linspace(1e-3, (n + 1) * np.pi, 20000)
    v = f(grid)
    roots = [brentq(f, a, b) for a, b, fa, fb in zip(grid[:-1], grid[1:], v[:-1], v[1:]) if fa * fb < 0]
    return np.array(roots[:n]) ** 2 / np.pi**2


def test_rigid_frequencies_are_sqrt_k(lab):
    r = natural_frequencies(RigidLinear(lab.replace(cx=0.0, cy=0.0)), 0.0)
    assert r.nu_n == pytest.approx(sorted([math.sqrt(lab.Ky_t), math.sqrt(lab.Kx_t)]), rel=1e-12)


@pytest.mark.parametrize("case_name", ["lab", "automotive"])
def test_flexible_without_rotary_inertia_gives_exact_beam_frequencies(case_name, request):
    case = request.getfixturevalue("lab" if case_name == "lab" else "automotive")
    bare = case.replace(cx=0.0, cy=0.0, inertia_ratio_given=1e-14)  # X3, X4 -> 0
    got = natural_frequencies(FlexibleLinear(bare, 4), 0.0).nu_n
    want = np.sort(np.concatenate([eb_frequencies(case.kx_beam, 4), eb_frequencies(case.ky_beam, 4)]))
    assert got == pytest.approx(want, rel=1e-9)


@pytest.mark.parametrize("case_name", ["laboratory", "automotive"])
def test_paper_frequencies_within_one_percent(case_name, lab, automotive):
    case = lab if case_name == "laboratory" else automotive
    ref = paper.NATURAL_FREQUENCIES[case_name]
    rigid = natural_frequencies(RigidLinear(case)).nu_n
    # the paper's model as printed (its Appendix A rotary form; the weak Rayleigh form of
    # the consistent model is 0.6 % lower for the automotive tube, README)
    flex = natural_frequencies(FlexibleLinear(case.with_idealization(torque_form="paper", load="follower"), 3)).nu_n
    assert rigid[:2] == pytest.approx(ref[:2], rel=0.01)
    assert flex[2:4] == pytest.approx(ref[2:4], rel=0.01)
    assert flex[0] == pytest.approx(ref[0], rel=0.01)
    if case_name == "automotive":
        assert flex[1] == pytest.approx(ref[1], rel=0.01)


def test_lab_second_flexible_frequency_is_the_exact_beam_value_not_the_papers(lab):
    """The paper prints 0.121 for both models; the flexible model gives 0.1195 (-1.24 %),
    which is the exact pinned-spring beam frequency: the shaft bends under its own inertia
    (kappa_x = 0.47 is not small). Documented in the README; not tuned."""
    flex = natural_frequencies(FlexibleLinear(lab, 3)).nu_n[1]
    assert flex == pytest.approx(eb_frequencies(lab.kx_beam, 1)[0], rel=1e-4)
    assert flex == pytest.approx(paper.NATURAL_FREQUENCIES["laboratory"][1], rel=0.015)


def test_convergence_in_terms(lab):
    vals = np.array([natural_frequencies(FlexibleLinear(lab, n)).nu_n[:4] for n in (2, 3, 4, 6)])
    assert np.max(np.abs(vals - vals[-1]) / vals[-1]) < 1e-6


def test_forward_and_backward_whirl(automotive):
    res = campbell(RigidLinear(automotive), [0.5, 1.0, 2.0])
    # backward mode falls with speed, forward mode rises; labels agree with the trend
    assert np.all(np.diff(res.nu_n[:, 0]) < 0) and np.all(np.diff(res.nu_n[:, 1]) > 0)
    assert not res.forward[:, 0].any() and res.forward[:, 1].all()
    # rigid gyroscopic split, closed form for Kx ~ Ky ignored: sum of squares is invariant
    nu = 1.0
    w = natural_frequencies(RigidLinear(automotive.replace(cx=0.0, cy=0.0)), nu).nu_n
    eta = automotive.eta
    assert w[0] ** 2 + w[1] ** 2 == pytest.approx(automotive.Kx_t + automotive.Ky_t + (eta * nu) ** 2, rel=1e-10)
    assert (w[0] * w[1]) ** 2 == pytest.approx(automotive.Kx_t * automotive.Ky_t, rel=1e-10)


def test_planar_at_rest(lab):
    assert set(natural_frequencies(RigidLinear(lab), 0.0).whirl) == {"planar"}


def test_consistent_rotary_form_recovers_rigid_gyroscopics(automotive):
    """In the weak Rayleigh form the predominantly rigid modes split with nu like eq 21."""
    nu = 2.0
    rig = natural_frequencies(RigidLinear(automotive), nu).nu_n[:2]
    rig0 = natural_frequencies(RigidLinear(automotive), 0.0).nu_n[:2]
    flex = natural_frequencies(FlexibleLinear(automotive, 3, rotary="consistent"), nu).nu_n[:2]
    flex0 = natural_frequencies(FlexibleLinear(automotive, 3, rotary="consistent"), 0.0).nu_n[:2]
    assert (flex - flex0) == pytest.approx(rig - rig0, rel=0.05)
