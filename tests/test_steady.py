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
