"""Periodic steady states of the reduced models and their branches (reduced_models/steady.py),
against what decides them without shooting: a long direct time response, the linear model
as the non-linear one's small-motion limit, a dense grid of exact linear steady states, and
the command line."""

import json
import math

import numpy as np
import pytest
from cli_inprocess import run_cli

from reduced_models import RigidLinear, RigidNonlinear
from reduced_models.frequencies import natural_frequencies
from reduced_models.response import simulate
from reduced_models.steady import BranchResult, branch, steady_state


@pytest.fixture(scope="module")
def one_degree(lab):
    """The laboratory machine at a 1 deg joint, its dampers at 5 % of critical (so that a
    time response settles in 100 revolutions)."""
    return lab.replace(alpha0=math.radians(1.0), delta0=math.radians(1.0)).with_damping_ratio(0.05)


def test_the_linear_steady_state_is_where_a_long_run_settles(one_degree):
    m = RigidLinear(one_degree)
    nu = 0.03
    ss = steady_state(m, nu, 0.0002)
    assert ss.stable and ss.newton_steps == 0 and ss.residual < 1e-9
    # direct integration (DOP853, not the period map) from rest, 120 revolutions
    r = simulate(m, nu, 0.0002, 120, method="dop853", rtol=1e-10, stations=(1.0,),
                 samples_per_rev=512)
    last = slice(-257, None)  # the last half revolution: one period
    got = np.max(np.hypot(r.outputs["U@1"][last], r.outputs["V@1"][last]))
    assert got == pytest.approx(ss.amplitudes["displacement"], rel=1e-5)
    assert np.allclose(r.x[:, -1], ss.state, atol=1e-6 * np.max(np.abs(ss.state)))


def test_the_non_linear_steady_state_tends_to_the_linear_one(one_degree):
    """At a 1 deg joint and a small torque eqs 19-20 about their orbit are eq 21's forced
    motion (their linearization) within the motion's own small size."""
    nu = 0.03
    lin = steady_state(RigidLinear(one_degree), nu, 0.0002)
    nl = steady_state(RigidNonlinear(one_degree), nu, 0.0002)
    assert nl.newton_steps > 0 and nl.residual < 1e-9
    for k in ("displacement", "gamma", "beta"):
        assert nl.amplitudes[k] == pytest.approx(lin.amplitudes[k], rel=0.01), k
    assert np.max(np.abs(nl.multipliers)) == pytest.approx(np.max(np.abs(lin.multipliers)),
                                                           rel=1e-3)


def test_the_branch_through_the_forced_resonance(one_degree):
    """The linear model's branch in nu through nu_n1 / 2 (eq 41: the joint excites at
    2 Omega): its peak is the maximum of the exact steady state's amplitude over nu, found
    without the branch (bounded scalar maximization), to 0.1 % in nu and 0.2 % in
    amplitude; no bifurcation on a stable linear branch."""
    from scipy.optimize import minimize_scalar

    m = RigidLinear(one_degree)
    half = 0.5 * natural_frequencies(m).nu_n[0]
    b = branch(m, "nu", 0.95 * half, 1.05 * half, gamma=0.0002, ds=0.05, max_dp=0.1)
    assert b.stop.startswith("reached") and b.bifurcations == [] and b.stable.all()
    ref = minimize_scalar(lambda nu: -steady_state(m, nu, 0.0002).amplitudes["displacement"],
                          bounds=(0.95 * half, 1.05 * half), method="bounded",
                          options={"xatol": 1e-6})
    peak = b.peak()
    assert peak["param"] == pytest.approx(ref.x, rel=1e-3)
    assert peak["displacement"] == pytest.approx(-ref.fun, rel=2e-3)


def test_continue_from_the_command_line(tmp_path):
    code, out, err = run_cli("continue", "--model", "rigid", "--param", "nu", "--from", "0.031",
                             "--to", "0.035", "--gamma", "0.0002", "--joint-deg", "1,1",
                             "--damping-ratio", "0.05", "--max-points", "12",
                             "--out", str(tmp_path), "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["param"] == "nu" and doc["points"] == 12 and doc["stop"] == "stopped after 12 points"
    r = BranchResult.load(tmp_path / doc["files"][0])
    assert r.peak() == doc["peak"] and (tmp_path / doc["files"][1]).exists()
    for args, needle in (
            (["--param", "nu", "--nu", "0.03", "--gamma", "0.0002"], "--nu is the continued"),
            (["--param", "nu"], "--gamma is required"),
            (["--model", "no-such-model", "--gamma", "0.0002"], "--model must be one of")):
        base = ["continue", "--from", "0.028", "--to", "0.03"]
        code, _, err = run_cli(*base, *(["--model", "rigid"] if "--model" not in args else []),
                               *args)
        assert code == 2 and needle in err and len(err.strip().splitlines()) == 1, err


def test_a_peak_next_to_a_fold_is_not_taken_from_a_parabola_in_the_parameter():
    """exudyn-rigid's whole branch (nu; bearing-end mm; stable) through a drawn driveline's
    softened resonance, the slow tier's holdout case (its forced check's non-linear regime,
    printed from BranchResult at the commit that found it): at the top, a neighbour just
    past the fold at nearly the same nu and a longer step down the stable side. The parabola
    in nu through these three puts the peak 8 % high; the other model of the same machine
    (rigid-exact) samples its top at 93.8459 mm, nu = 0.0458221, and the peak, taken in the
    arclength next to a fold, matches it to 0.05 %."""
    from ujoint.steady import BranchResult

    p = np.array([0.0438315015, 0.0439584135, 0.0441278715, 0.0443420155, 0.0445936505,
        0.0448461492, 0.04509011, 0.0452566026, 0.0454257254, 0.045539557, 0.0456536879,
        0.0457292202, 0.0458029829, 0.0458495262, 0.0458909512, 0.0459122461,
        0.0459212835, 0.0459206852, 0.0459101685, 0.0458862237, 0.0458612949,
        0.045834366, 0.045819671, 0.0458208195, 0.045842982, 0.0458923879, 0.0459265058,
        0.0459883388, 0.0460842538, 0.0461923521, 0.0463435304, 0.0469273279])
    a = np.array([3.403, 3.5778, 3.8466, 4.2606, 4.8969, 5.7894, 7.0678, 8.3545,
        10.2929, 12.2365, 15.1578, 18.0802, 22.4599, 26.8175, 33.2912, 39.6172, 45.7263,
        54.3863, 62.2002, 72.2121, 80.0124, 87.4902, 92.0303, 93.8446, 92.5649, 87.3336,
        83.1942, 75.0599, 61.2766, 45.2826, 27.6661, 8.8097])
    stable = np.array([1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0,
        0, 1, 1, 1, 1, 1, 1, 1, 1, 1])
    m = np.where(stable[:, None] > 0, 0.5, 1.5) * np.ones((len(p), 2)) + 0j
    b = BranchResult(case="c", model="m", param="nu", nu=1.0, gamma=0.0, values=p,
                     states=np.zeros((len(p), 2)), amplitude={"displacement": a},
                     multipliers=m, bifurcations=[], stop="")
    i = int(np.argmax(a))
    old = np.polyfit(p[i - 1:i + 2], a[i - 1:i + 2], 2)
    assert float(np.polyval(old, -old[1] / (2 * old[0]))) > 1.05 * 93.8459
    pk = b.peak()
    assert pk["displacement"] == pytest.approx(93.8459, rel=5e-4)
    assert pk["param"] == pytest.approx(0.0458221, rel=1e-4)
