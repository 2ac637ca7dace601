"""Compiled right-hand sides of the reduced non-linear rigid shafts, the exact Hooke joint's
(:func:`evaluate`) and eqs 19-20's (:func:`eqs_19_20`), and their one fixed-step DOP853
integrator (:func:`integrate`, ``kind`` ``HOOKE`` or ``EQS_19_20``) and trajectory.

Everything in one module on purpose: numba's cache does not see a change in a compiled
function of another module that a cached one calls (it kept the old integrator), and a
compiled function that takes the right-hand side as an argument is not cached at all.

The exact joint (:mod:`.hooke_exact`, Kane's equations in the joint angles): SI with rates
in rad/s; the state passed in and out is ``(theta1, theta2, dtheta1/dtau, dtheta2/dtau)``
in ``tau = Omega t``; ``p`` (float64 array, see :data:`P_NAMES`) holds the machine and the
idealization codes; ``D``, ``C0``, ``S0`` are the constant frames of
:class:`.hooke_exact.RigidExactHooke`. Eqs 19-20 (:class:`.rigid.RigidNonlinear`, the same
equations as its numpy ``rhs``, without Python's per-call cost): the state (gamma, beta,
gamma', beta') in tau, ``p`` of :data:`EQS_19_20_P` (bearing 0: the paper's moving axes,
1: fixed axes).
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ujoint.errors import SolverError

from ._tableau import A as _A
from ._tableau import B as _B
from ._tableau import C as _C

# codes of the idealization fields, in the order of ujoint.cases' tuples
LAW_DRIVING_TORQUE, LAW_NOMINAL_POWER, LAW_CONSTANT, LAW_MEASURED_POWER = 0, 1, 2, 3
DIR_FOLLOWER, DIR_AXIAL, DIR_SEMITANGENTIAL = 0, 1, 2
BEARING_MOVING, BEARING_FIXED = 0, 1
P_NAMES = ("Omega", "T0", "l", "J", "Jz", "ic", "kx", "ky", "cx", "cy", "law", "direction",
           "bearing", "alpha0", "delta0")
EQS_19_20_P = ("nu", "Gamma", "eta", "Kx", "Ky", "Cx", "Cy", "alpha0", "delta0", "bearing")
HOOKE, EQS_19_20 = 0, 1
H_OMEGA = 0.08  # step of the fixed-step integration, per unit of the fastest rate (rad)
MIN_STEPS = 48


def steps_for(case, nu: float, per: float) -> int:
    """Fixed steps over ``per`` (tau) for a rigid shaft of ``case``: the fastest rate is the
    bearing modes' nu_n / nu (at rest, raised by the torque and the gyroscopic terms by far
    less than the margin H_OMEGA leaves) plus the joint's 2 per tau."""
    w = math.sqrt(max(case.Kx_t, case.Ky_t)) / nu + 2.0
    return max(MIN_STEPS, int(math.ceil(per * w / H_OMEGA)))


@nb.njit(cache=True)
def _cross(a, b):
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


@nb.njit(cache=True)
def _rx(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


@nb.njit(cache=True)
def _ry(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


@nb.njit(cache=True)
def _rz(t):
    c, s = math.cos(t), math.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@nb.njit(cache=True)
def nominal_ratio(phi, a0, d0):
    """Speed ratio of the undeflected driven shaft at driving angle phi (exact Hooke)."""
    ca, sa, cd, sd = math.cos(a0), math.sin(a0), math.cos(d0), math.sin(d0)
    a = ca * math.cos(phi)
    b = sa * sd * math.cos(phi) + cd * math.sin(phi)
    return ca * cd / (a * a + b * b)


@nb.njit(cache=True)
def evaluate(tau, x, p, D, C0, S0):
    """(dx/dtau, load torque T_L, driving torque T_d, spin rate about the load axis) at
    ``tau`` for state ``x`` (see the module docstring)."""
    Om, T0, l, J, Jz, ic = p[0], p[1], p[2], p[3], p[4], p[5]
    kx, ky, cx, cy = p[6], p[7], p[8], p[9]
    law, direction, bearing = int(p[10]), int(p[11]), int(p[12])
    Rd = D @ _rz(tau)
    Rc = Rd @ _rx(x[0]) @ C0
    Rs = Rc @ _ry(x[1]) @ S0
    K = D[:, 2].copy()
    a1 = Rd[:, 0].copy()
    a2 = Rc[:, 1].copy()
    k = Rs[:, 2].copy()
    d1, d2 = x[2] * Om, x[3] * Om
    wc = Om * K + d1 * a1
    ws = wc + d2 * a2
    ac_r = d1 * _cross(Om * K, a1)
    as_r = ac_r + d2 * _cross(wc, a2)
    # shaft inertia about O in the global frame: J I + (Jz - J) k k^T
    kw = k @ ws
    ka = k @ as_r
    Igws = J * ws + (Jz - J) * kw * k
    Igas = J * as_r + (Jz - J) * ka * k
    rest_s = Igas + _cross(ws, Igws)
    Iga1 = J * a1 + (Jz - J) * (k @ a1) * k
    Iga2 = J * a2 + (Jz - J) * (k @ a2) * k
    m00 = a1 @ Iga1 + ic
    m01 = a1 @ Iga2
    m11 = a2 @ Iga2
    # bearing force at the end p = l k
    pe = l * k
    kd = _cross(ws, k)
    if bearing == BEARING_FIXED:
        ve = l * kd
        F = np.array([-kx * pe[0] - cx * ve[0], -ky * pe[1] - cy * ve[1], 0.0])
    else:  # eqs 9-10: along the moving axes i2, j2 of the shaft's Euler angles
        g = -math.asin(k[1])
        b = math.atan2(k[0], k[2])
        cg, sg, cb, sb = math.cos(g), math.sin(g), math.cos(b), math.sin(b)
        gd = -kd[1] / cg
        bd = (k[2] * kd[0] - k[0] * kd[2]) / (k[0] * k[0] + k[2] * k[2])
        fi = -kx * l * sb - cx * l * bd * cg
        fj = ky * l * sg * cb + cy * l * gd
        F = fi * np.array([cb, 0.0, -sb]) + fj * np.array([sb * sg, cg, cb * sg])
    Mb = _cross(pe, F)
    # load direction
    if direction == DIR_FOLLOWER:
        dvec = k
    elif direction == DIR_AXIAL:
        dvec = np.array([0.0, 0.0, 1.0])
    else:  # mean moment of a second Hooke joint to a load of fixed axis z
        dvec = (k + np.array([0.0, 0.0, 1.0])) / (1.0 + k[2])
    spin = ws @ dvec
    q0 = a1 @ (Mb - rest_s) - ic * (a1 @ ac_r)
    q1 = a2 @ (Mb - rest_s)
    qd0, qd1 = -(a1 @ dvec), -(a2 @ dvec)
    if law == LAW_DRIVING_TORQUE:
        # unknowns (theta1'', theta2'', T_L): Kane's two equations and the driving torque
        # K . dH/dt - K . Mb + T_L K . d = T0 (angular momentum of cross + shaft about K)
        A = np.array([[m00, m01, -qd0], [m01, m11, -qd1],
                      [K @ Iga1, K @ Iga2, K @ dvec]])
        r = np.array([q0, q1, T0 + K @ Mb - K @ rest_s - ic * (K @ ac_r)])
        sol = np.linalg.solve(A, r)
        dd0, dd1, TL = sol[0], sol[1], sol[2]
    else:
        if law == LAW_NOMINAL_POWER:
            TL = T0 / nominal_ratio(tau, p[13], p[14])
        elif law == LAW_CONSTANT:
            TL = T0
        else:  # constant power T0 Omega on the measured spin
            TL = T0 * Om / spin
        det = m00 * m11 - m01 * m01
        r0, r1 = q0 + TL * qd0, q1 + TL * qd1
        dd0 = (m11 * r0 - m01 * r1) / det
        dd1 = (m00 * r1 - m01 * r0) / det
    alpha_s = as_r + dd0 * a1 + dd1 * a2
    Td = (K @ (J * alpha_s + (Jz - J) * (k @ alpha_s) * k + _cross(ws, Igws))
          + ic * (K @ ac_r) - K @ Mb + TL * (K @ dvec))
    dx = np.array([x[2], x[3], dd0 / (Om * Om), dd1 / (Om * Om)])
    return dx, TL, Td, spin


@nb.njit(cache=True)
def _f(tau, x, p, D, C0, S0):
    return evaluate(tau, x, p, D, C0, S0)[0]


@nb.njit(cache=True)
def eqs_19_20(tau, x, p):
    """dx/dtau of eqs 19-20 (:class:`.rigid.RigidNonlinear`, the exact speed ratio) at
    ``tau``, state (gamma, beta, gamma', beta'), ``p`` of :data:`EQS_19_20_P`."""
    nu, G, eta = p[0], p[1], p[2]
    Kx, Ky, Cx, Cy = p[3], p[4], p[5], p[6]
    a0, d0 = p[7], p[8]
    g, b, gd, bd = x[0], x[1], x[2], x[3]
    ca, sa, cd, sd = math.cos(a0), math.sin(a0), math.cos(d0), math.sin(d0)
    ct, st = math.cos(tau), math.sin(tau)
    # the driving arm in the undeflected driven frame, and the exact speed ratio p2
    ua = ca * ct
    ub = sa * sd * ct + cd * st
    uc = sa * cd * ct - sd * st
    p2 = ca * cd / (ua * ua + ub * ub)
    cb, sb, cg, sg = math.cos(b), math.sin(b), math.cos(g), math.sin(g)
    # the arm in the moving frame; the joint's moment T0 / (e_n . K) along e_n, over T0
    ax2 = cb * ua - sb * uc
    ay2 = sb * sg * ua + cg * ub + cb * sg * uc
    az2 = sb * cg * ua - sg * ub + cb * cg * uc
    jc = -sa * sb * cg - ca * sd * sg + ca * cd * cb * cg
    mjx, mjy = -az2 * ax2 / jc, -az2 * ay2 / jc
    if int(p[9]) == 0:  # eqs 11-12 over J Omega0^2
        mbx = -Ky * sg * cb - Cy * nu * gd
        mby = -Kx * sb - Cx * nu * bd * cg
    else:  # along the fixed axes on the end (sb cg, -sg, cb cg), moment r x F in x2y2z2
        rx, ry, rz = sb * cg, -sg, cb * cg
        vx, vy = cb * cg * bd - sb * sg * gd, -cg * gd
        fx = -Kx * rx - Cx * nu * vx
        fy = -Ky * ry - Cy * nu * vy
        mx_, my_, mz_ = -rz * fy, rz * fx, rx * fy - ry * fx
        mbx = cb * mx_ - sb * mz_
        mby = sb * sg * mx_ + cg * my_ + cb * sg * mz_
    mx = 2.0 * G * mjx + mbx
    my = 2.0 * G * mjy + mby
    nu2 = nu * nu
    gdd = (mx - nu2 * ((1.0 - eta) * bd * bd * cg * sg + eta * bd * cg * p2)) / nu2
    bdd = (my - nu2 * ((eta - 2.0) * bd * gd * sg - eta * gd * p2)) / (nu2 * cg)
    return np.array([gd, bd, gdd, bdd])


@nb.njit(cache=True)
def _rhs_of(kind, t, x, p, D, C0, S0):
    if kind == HOOKE:
        return evaluate(t, x, p, D, C0, S0)[0]
    return eqs_19_20(t, x, p)


@nb.njit(cache=True)
def integrate(kind, X0, t0, t1, steps, p, D, C0, S0, A, B, C):
    """Every row of ``X0`` integrated from ``t0`` to ``t1`` (tau) with ``steps`` fixed
    DOP853 steps (tableau A, B, C); returns the final states. ``D, C0, S0``: the exact
    joint's frames (any 3 x 3 arrays for eqs 19-20)."""
    m, n = X0.shape
    ns = len(B)
    h = (t1 - t0) / steps
    out = X0.copy()
    Kst = np.empty((ns, n))
    for r in range(m):
        x = X0[r].copy()
        for s in range(steps):
            t = t0 + s * h
            for i in range(ns):
                xi = x.copy()
                for j in range(i):
                    if A[i, j] != 0.0:
                        xi += h * A[i, j] * Kst[j]
                Kst[i] = _rhs_of(kind, t + C[i] * h, xi, p, D, C0, S0)
            for i in range(ns):
                x += h * B[i] * Kst[i]
        out[r] = x
    return out


def flow(kind, X0, t0, t1, steps, p, D, C0, S0, where: str):
    """Rows of ``X0`` integrated from tau = ``t0`` to ``t1`` by :func:`integrate` with the
    engines' tableau; a SolverError naming ``where`` when the integration leaves the finite
    numbers."""
    X = np.ascontiguousarray(np.atleast_2d(X0), dtype=float)
    out = integrate(kind, X, float(t0), float(t1), int(steps), p, D, C0, S0, _A, _B, _C)
    if not np.all(np.isfinite(out)):
        raise SolverError(f"{where}: the integration left the finite numbers")
    return out


@nb.njit(cache=True)
def trajectory(x0, t0, t1, steps, every, p, D, C0, S0, A, B, C):
    """One trajectory with ``steps`` fixed steps, sampled every ``every`` steps: (tau, x,
    T_L, T_d, spin) at the samples, the start included."""
    n = len(x0)
    ns = len(B)
    h = (t1 - t0) / steps
    nout = steps // every + 1
    T = np.empty(nout)
    X = np.empty((nout, n))
    Q = np.empty((nout, 3))
    Kst = np.empty((ns, n))
    x = x0.copy()
    o = 0
    for s in range(steps + 1):
        t = t0 + s * h
        if s % every == 0 and o < nout:
            _, TL, Td, spin = evaluate(t, x, p, D, C0, S0)
            T[o] = t
            X[o] = x
            Q[o, 0], Q[o, 1], Q[o, 2] = TL, Td, spin
            o += 1
        if s == steps:
            break
        for i in range(ns):
            xi = x.copy()
            for j in range(i):
                if A[i, j] != 0.0:
                    xi += h * A[i, j] * Kst[j]
            Kst[i] = _f(t + C[i] * h, xi, p, D, C0, S0)
        for i in range(ns):
            x += h * B[i] * Kst[i]
    return T[:o], X[:o], Q[:o]
