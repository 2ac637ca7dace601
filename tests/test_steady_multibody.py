"""Periodic steady states and attractors beyond the reduced models: the two-point (measured)
period map of ujoint.continuation, the multibody machine's steady states (multibody/steady.py)
against the reduced non-linear model of the same machine, and ujoint.steady.find_attractor
against direct integration (a period-2 orbit it must find, a quasi-periodic response it must
not call periodic)."""

import json
import math
from dataclasses import dataclass

import numpy as np
import pytest
from cli_inprocess import run_cli
from scipy.integrate import solve_ivp

from comparisons.machines import about_the_axis
from reduced_models import RigidNonlinear
from reduced_models.steady import steady_state as reduced_steady_state
from ujoint import continuation as cont
from ujoint import steady as core
from ujoint.errors import InputError


# ---- the two-point map: a measured start --------------------------------------------------
def test_a_two_point_map_has_the_period_maps_fixed_point_and_multipliers():
    """P(z) = Phi z + b, measured from a start x that the 'solver' distorts into z0 = A x
    + c (as a multibody run closes its start onto the constraints): the fixed point, the
    multipliers (eig Phi, not of anything involving A) and the branch's fold test follow."""
    rng = np.random.default_rng(3)
    Phi = np.array([[0.5, 0.3], [-0.2, 0.7]])
    A = np.eye(2) + 0.3 * rng.standard_normal((2, 2))
    c = np.array([0.01, -0.02])

    def measured(X, p):
        z0 = X @ A.T + c
        return np.hstack([z0, z0 @ Phi.T + np.array([p, 1.0])])

    prob = cont.MapProblem(measured, 2, two_point=True)
    x, J, _ = cont.fixed_point(prob, [0.0, 0.0], 0.4)
    z = x @ A.T + c
    assert np.allclose(z, np.linalg.solve(np.eye(2) - Phi, [0.4, 1.0]), atol=1e-12)
    assert np.allclose(np.sort_complex(cont.multipliers(J)),
                       np.sort_complex(np.linalg.eigvals(Phi)), atol=1e-8)
    b = cont.continue_branch(prob, x, 0.4, 0.6, ds=0.05)
    assert b.stop.startswith("reached") and not b.bifurcations
    # forward differences (n + 1 maps, the multibody families' choice): the same on an
    # affine map, to rounding
    fwd = cont.MapProblem(measured, 2, two_point=True, difference="forward")
    xf, Jf, _ = cont.fixed_point(fwd, [0.0, 0.0], 0.4)
    assert np.allclose(xf, x, atol=1e-10) and np.allclose(Jf, J, atol=1e-8)
    with pytest.raises(InputError, match="difference must be"):
        cont.MapProblem(measured, 2, difference="backward")
    with pytest.raises(InputError, match="two-point"):
        prob.doubled()
    with pytest.raises(InputError, match="one-point"):
        cont.switch_branch(prob, b.points[0], 1.0)


# ---- the multibody machine ----------------------------------------------------------------
@pytest.fixture(scope="module")
def one_degree_axis(lab):
    """The laboratory machine at a 1 deg joint on the fixed-axes bearing law (exudyn-rigid's
    native spring-damper, and a law eqs 19-20 implement)."""
    return about_the_axis(lab.replace(alpha0=math.radians(1.0), delta0=math.radians(1.0)))


def test_the_multibody_steady_state_is_the_reduced_models(one_degree_axis):
    """Below the forced resonance (nu = 0.058, 3 % under nu_n2 / 2) exudyn-rigid's steady
    state against eqs 19-20's on the same machine: amplitudes to 0.2 % (measured 0.07 %),
    multipliers to 1e-6 (the step error of the map); and a time response from its start at
    half the map's steps stays on it."""
    from multibody import make_model
    from multibody.steady import replay, steady_state

    nu, g = 0.058, 0.0002
    mb = steady_state(make_model("exudyn-rigid", one_degree_axis), nu, g)
    red = reduced_steady_state(RigidNonlinear(one_degree_axis), nu, g)
    assert mb.residual < 1e-8 and mb.stable and red.stable
    for k in ("displacement", "gamma", "beta"):
        assert mb.amplitudes[k] == pytest.approx(red.amplitudes[k], rel=2e-3), k
    assert np.sort(np.abs(mb.multipliers)) == pytest.approx(np.sort(np.abs(red.multipliers)),
                                                            abs=1e-6)
    again = replay(make_model("exudyn-rigid", one_degree_axis), nu, g, mb.state)
    assert again["displacement"] == pytest.approx(mb.amplitudes["displacement"], rel=1e-3)


def test_a_multibody_branch_from_the_command_line(tmp_path):
    code, out, err = run_cli("continue", "--case", "lab", "--model", "exudyn-rigid", "--from",
                             "0.05", "--to", "0.052", "--gamma", "0.0002", "--max-points", "3",
                             "--out", str(tmp_path), "--json")
    assert code == 0, err
    doc = json.loads(out)
    assert doc["model"] == "exudyn-rigid" and doc["points"] >= 3
    assert (tmp_path / doc["files"][1]).stat().st_size > 0
    code, _, err = run_cli("continue", "--case", "lab", "--model", "exudyn-rigid", "--from",
                           "0.05", "--to", "0.052", "--gamma", "0.0002", "--doubled", "0.06")
    assert code == 2 and "--doubled" in err and "Traceback" not in err
    code, _, err = run_cli("continue", "--case", "lab", "--model", "exudyn-rigid", "--param",
                           "alpha0", "--from", "1", "--to", "2", "--gamma", "0.0002", "--nu", "0.05")
    assert code == 2 and "param" in err and len(err.strip().splitlines()) == 1


# ---- attractors ---------------------------------------------------------------------------
Q, DAMP, BETA = 0.3, 0.02, 1.0  # a damped Mathieu-Duffing oscillator, period pi


def _rhs(t, y, a):
    return [y[1], -DAMP * y[1] - (a - 2 * Q * np.cos(2 * t)) * y[0] - BETA * y[0] ** 3]


@dataclass
class _Family(core.Family):
    """The oscillator's map over ``periods`` periods pi (a Family of ujoint.steady)."""

    def __post_init__(self):
        self.n, self.scale = 2, 1.0

    def period_map(self, X, p):
        X = np.atleast_2d(X)
        out = []
        for x in X:
            s = solve_ivp(_rhs, (0.0, self.periods * math.pi), x, args=(p,), method="DOP853",
                          rtol=1e-11, atol=1e-13)
            out.append(s.y[:, -1])
        return np.array(out)

    def amplitudes(self, p, x):
        s = solve_ivp(_rhs, (0.0, self.periods * math.pi), x, args=(p,), method="DOP853",
                      rtol=1e-11, atol=1e-13, dense_output=True)
        y = s.sol(np.linspace(0, self.periods * math.pi, 801))[0]
        return {"displacement": float(np.max(np.abs(y))), "gamma": 0.0, "beta": 0.0}


class _Model:
    name = "mathieu-duffing"

    class case:
        name = "oscillator"


def _section(a, y0, periods=400):
    s = solve_ivp(_rhs, (0.0, periods * math.pi), y0, args=(a,), method="DOP853", rtol=1e-10,
                  atol=1e-12, t_eval=math.pi * np.arange(periods - 60, periods + 1))
    return s.y.T


def test_the_attractor_inside_the_tongue_is_a_period_two_orbit():
    """Inside the first Mathieu tongue (a = 1, q = 0.3: b_1 < a < a_1) the origin is
    unstable and the hardening cubic bounds the motion on a stable period-2 orbit (the
    response oscillates at half the excitation's frequency). Found from a 400-period
    response; its amplitude against that response's last two periods, and its multipliers
    inside the unit circle."""
    a = 1.0
    sec = _section(a, [0.01, 0.0])
    att = core.find_attractor(lambda k: _Family(_Model(), "nu", a, 0.0, periods=k), sec)
    assert att.kind == "periodic" and att.periods == 2, att.tried
    assert att.tried[0]["result"] == "unstable"  # the origin, period 1
    assert att.stable and att.distance < 1e-3
    s = solve_ivp(_rhs, (0.0, 400 * math.pi), [0.01, 0.0], args=(a,), method="DOP853",
                  rtol=1e-10, atol=1e-12, dense_output=True)
    late = np.max(np.abs(s.sol(np.linspace(398 * math.pi, 400 * math.pi, 801))[0]))
    assert att.amplitudes["displacement"] == pytest.approx(late, rel=1e-4)


def test_a_quasi_periodic_response_is_not_called_periodic():
    """Undamped and outside the tongue (a = 2.1: the origin is a centre, the free
    oscillation incommensurate with the excitation): the response from a finite start is
    quasi-periodic; no stable orbit of 1, 2 or 4 periods attracts it."""
    global DAMP
    saved, DAMP = DAMP, 0.0
    try:
        sec = _section(2.1, [0.2, 0.0])
        att = core.find_attractor(lambda k: _Family(_Model(), "nu", 2.1, 0.0, periods=k), sec)
    finally:
        DAMP = saved
    assert att.kind == "not periodic" and att.periods is None, att.tried
    assert att.section_spread > 0.05  # its section points scatter on a closed curve
