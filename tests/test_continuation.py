"""Shooting and pseudo-arclength continuation (ujoint/continuation.py) on problems whose
answers are known without it: a damped oscillator's Neimark-Sacker point (zero damping),
the Mathieu equation's period doublings (scipy.special.mathieu_a / mathieu_b), the forced
Duffing oscillator's folds (harmonic balance), and the reduced models' linear forced steady
state against a long time response."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.special import mathieu_a, mathieu_b

from ujoint import continuation as cont
from ujoint.errors import InputError


def _flow_map(rhs, period, rtol=1e-11):
    """The map over one period of x' = rhs(t, x, p) (period(p) long) on the rows of X, all
    rows in one integration (the right-hand sides below are elementwise in the state)."""
    def P(X, p):
        X = np.atleast_2d(X)
        shape = X.T.shape
        s = solve_ivp(lambda t, y: np.asarray(rhs(t, y.reshape(shape), p)).ravel(),
                      (0.0, period(p)), X.T.ravel(), method="DOP853", rtol=rtol, atol=1e-13)
        return s.y[:, -1].reshape(shape).T
    return P


# ---- Neimark-Sacker: a complex pair leaves the unit circle where the damping changes sign
def test_neimark_sacker_where_the_damping_vanishes():
    w0 = 0.7  # multipliers exp((-c/2 +- i w0) pi): a complex pair, away from +-1
    P = _flow_map(lambda t, y, c: [y[1], -c * y[1] - w0**2 * y[0]], lambda c: math.pi)
    b = cont.continue_branch(cont.MapProblem(P, 2, p_scale=0.2), [0.0, 0.0], 0.1, -0.1,
                             ds=0.05)
    kinds = [(x.kind, x.point.p) for x in b.bifurcations]
    assert [k for k, _ in kinds] == ["neimark-sacker"], kinds
    assert kinds[0][1] == pytest.approx(0.0, abs=1e-4)
    assert b.points[0].stable and not b.points[-1].stable
    # the multipliers are the closed form's at every point
    for pt in b.points:
        assert np.max(np.abs(pt.multipliers)) == pytest.approx(math.exp(-pt.p * math.pi / 2),
                                                                 rel=1e-6)


# ---- period doubling: the Mathieu equation's first tongue, and the doubled branch --------
Q = 0.3


def _mathieu_duffing(beta):
    return _flow_map(lambda t, y, a: [y[1], -(a - 2 * Q * np.cos(2 * t)) * y[0] - beta * y[0]**3],
                     lambda a: math.pi)


def test_period_doublings_at_the_mathieu_tongue_edges():
    """The trivial solution of y'' + (a - 2 q cos 2t) y = 0 (period pi) loses stability
    through -1 at a = b_1(q) and regains it at a = a_1(q) (scipy's Mathieu values)."""
    P = _mathieu_duffing(0.0)
    b = cont.continue_branch(cont.MapProblem(P, 2, p_scale=1.0), [0.0, 0.0], 0.5, 1.6, ds=0.05,
                             locate_tol=1e-7)
    pd = [x.point.p for x in b.bifurcations if x.kind == "period-doubling"]
    assert pd == pytest.approx([mathieu_b(1, Q), mathieu_a(1, Q)], abs=2e-6)
    # conservative: the pair stays on the unit circle outside the tongue, no false alarms
    assert all(x.kind == "period-doubling" for x in b.bifurcations), b.bifurcations


def test_the_doubled_branch_leaves_the_period_doubling_point():
    """With a hardening cubic term the period-2 solutions bifurcate from the trivial branch
    at b_1(q); the switched branch's points are fixed points of P o P, not of P, and their
    amplitude grows from zero."""
    beta = 1.0
    prob = cont.MapProblem(_mathieu_duffing(beta), 2, p_scale=1.0)
    b = cont.continue_branch(prob, [0.0, 0.0], 0.5, 1.0, ds=0.05, locate_tol=1e-7)
    (pd,) = [x for x in b.bifurcations if x.kind == "period-doubling"]
    two = cont.switch_branch(prob, pd.point, 0.2, ds=0.02, max_points=30)
    pts = two.points[1:]
    assert len(pts) >= 5, two.stop
    amp = [np.linalg.norm(p.x) for p in pts]
    assert amp[-1] > amp[0] > 0  # it moves away from zero
    for p in pts[::3]:
        x2 = prob.doubled()(p.x, p.p)[0]
        x1 = prob(p.x, p.p)[0]
        assert np.linalg.norm(x2 - p.x) < 1e-7 and np.linalg.norm(x1 - p.x) > 1e-3


# ---- folds: the forced Duffing oscillator against harmonic balance ------------------------
ZETA, BETA, F = 0.05, 0.05, 0.25


def _duffing_hb_folds():
    """Frequencies where the first harmonic balance, ((1 + 3/4 b A^2 - w^2)^2 + (2 z w)^2)
    A^2 = F^2, has a double root in u = A^2 (the folds of its resonance curve): the zeros of
    the cubic's discriminant, bracketed on a grid and refined by brentq."""
    from scipy.optimize import brentq

    def disc(w):
        k, c = 0.75 * BETA, 1 - w**2
        a, b, cc, d = k**2, 2 * k * c, c**2 + (2 * ZETA * w) ** 2, -F**2
        return 18 * a * b * cc * d - 4 * b**3 * d + b**2 * cc**2 - 4 * a * cc**3 - 27 * a**2 * d**2

    ws = np.linspace(0.9, 1.6, 2001)
    v = disc(ws)
    return np.array([brentq(disc, ws[i], ws[i + 1], xtol=1e-12)
                     for i in np.flatnonzero(np.sign(v[:-1]) != np.sign(v[1:]))])


def test_duffing_folds_where_harmonic_balance_puts_them():
    def rhs(t, y, w):
        return [y[1], -2 * ZETA * y[1] - y[0] - BETA * y[0]**3 + F * math.cos(w * t)]

    prob = cont.MapProblem(_flow_map(rhs, lambda w: 2 * math.pi / w, rtol=1e-9), 2, p_scale=0.3)
    x0, _, _ = cont.fixed_point(prob, [0.0, 0.0], 0.95)
    b = cont.continue_branch(prob, x0, 0.95, 1.25, ds=0.05, ds_max=0.2, max_points=300, max_dp=0.1)
    folds = sorted(x.point.p for x in b.bifurcations if x.kind == "fold")
    assert len(folds) == 2, (b.bifurcations, b.stop)
    hb = _duffing_hb_folds()
    assert len(hb) == 2
    # measured: 1.09842 and 1.10081 against 1.09825 and 1.10044 (the one-term balance's
    # own error is of the order of (beta A^2)^2 / 32, here ~0.3 %)
    assert folds == pytest.approx(sorted(hb), rel=3e-3)
    # at a fold one multiplier is +1 (an independent test of the location: the Jacobian)
    for x in b.bifurcations:
        if x.kind == "fold":
            assert np.min(np.abs(x.point.multipliers - 1.0)) < 2e-3
    # between the folds the middle branch is unstable, the outer ones stable
    s = [p.stable for p in b.points]
    assert s[0] and s[-1] and not all(s)
    # longer steps (the tangent turning by up to 0.5 rad): fewer points, the same folds,
    # since each is located by bisection, not read off the points
    coarse = cont.continue_branch(prob, x0, 0.95, 1.25, ds=0.05, ds_max=0.2, max_points=300,
                                  max_dp=0.1, max_angle=0.5)
    assert len(coarse.points) < len(b.points)
    assert sorted(x.point.p for x in coarse.bifurcations if x.kind == "fold") == pytest.approx(
        folds, abs=1e-4)


def test_bad_continuation_input():
    prob = cont.MapProblem(lambda X, p: X * 0.5, 1)
    with pytest.raises(InputError, match="p0 != p_end"):
        cont.continue_branch(prob, [0.0], 1.0, 1.0)
    with pytest.raises(InputError, match="ds must be > 0"):
        cont.continue_branch(prob, [0.0], 0.0, 1.0, ds=-1.0)
    with pytest.raises(InputError, match="max_angle must be > 0"):
        cont.continue_branch(prob, [0.0], 0.0, 1.0, max_angle=0.0)
    with pytest.raises(InputError, match="no multiplier near -1"):
        cont.switch_branch(prob, cont.Point(0.5, np.zeros(1), np.array([0.5]), np.zeros(2)), 1.0)


def test_a_long_shooting_step_is_shortened_and_still_converges():
    """P(x) = 0.5 x + 5 (fixed point 10), from 0 with steps of at most 1.5: five shortened
    steps and one or two full ones reach it; with a budget of three shortened steps it
    fails, saying so."""
    from ujoint.errors import SolverError

    prob = cont.MapProblem(lambda X, p: 0.5 * X + 5.0, 1, scale=1.0)
    x, J, steps = cont.fixed_point(prob, [0.0], 0.0, max_step=1.5)
    assert x[0] == pytest.approx(10.0, abs=1e-9) and steps <= 2  # the differenced Jacobian
    assert J[0, 0] == pytest.approx(0.5)
    with pytest.raises(SolverError, match="3 shortened"):
        cont.fixed_point(prob, [0.0], 0.0, max_step=1.5, max_newton=3)
