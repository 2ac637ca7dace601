"""A rigid shaft on an exact Hooke joint: two joint angles, Kane's equations, no approximation.

Eqs 19-20 take the driven spin and the joint's moment from the *undeflected* joint geometry
(a small-deflection simplification of the paper). That is harmless about the undeflected
shaft, but with an angled joint the torque deflects the shaft by a degree or two, and the
stability of that deflected steady motion then depends on the simplification. This model
has none; it is the independent third model that decides between eqs 19-20 and the
Exudyn model there (docs/multibody.md, "Floquet multipliers about a deflected steady
motion").

Kinematics (the global frame is the undeflected driven frame xyz of the paper, Fig 2; the
driving axis ``K`` and the driving arm at ``t = 0`` are those of
``R0 = Ry(alpha0) Rx(delta0)``, ``D = R0^T`` with columns ``a1(0), K x a1(0), K``):

* driving shaft ``R_d(t) = D Rz(Omega t)`` (prescribed); its arm ``a1 = R_d e_x``;
* cross ``R_c = R_d Rx(theta1) C0``: it turns about ``a1`` by ``theta1``; its second arm
  ``a2 = R_c e_y`` (``C0`` puts ``a2 = unit(z x a1)`` at ``t = 0``, ``theta = 0``);
* driven shaft ``R_s = R_c Ry(theta2) S0``: it turns about ``a2`` by ``theta2``; its axis
  ``k = R_s e_z`` (``S0``: the undeflected shaft at ``t = 0``).

The generalized coordinates are the joint angles ``theta1, theta2`` (both the shaft's two
lateral freedoms and, through the joint, its spin). Angular velocities
``w_c = Omega K + theta1' a1``, ``w_s = w_c + theta2' a2``; accelerations follow from
``a1' = Omega K x a1`` and ``a2' = w_c x a2``. Kane's equations about the fixed joint
centre O, for each body ``sum (dw/dtheta_i') . (I alpha + w x I w) = Q_i``: the shaft with
``diag(J, J, Jz)`` about O in its own frame, the cross isotropic (``cross_inertia``,
default 1 % of Jz, as the Exudyn model's). Active moments about O: the bearing force at
the end ``p = l k``, ``F = -(kx p_x + cx p_x', ky p_y + cy p_y', 0)`` (the fixed law:
springs along the fixed x and y axes, as ``bearing="fixed"``), and the follower load torque
``-T_L k`` with ``T_L = T0 / p2(Omega t)`` (the "power" law: ``p2`` the undeflected joint's
speed ratio, so that the driving torque is on average the paper's T0).

The state is ``x = (theta1, theta2, dtheta1/dtau, dtheta2/dtau)`` in ``tau = Omega t``.
The joint angles of the undeflected shaft repeat only after a full driving turn (a half
turn flips the cross-piece's arms), while the motion of the bearing end repeats after half
a turn; :meth:`half_turn_map` maps the bearing end's state ``z`` over that period (joint
state from ``z`` by inverse kinematics, integration, ``z`` back), and :mod:`.orbit` uses it.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ujoint.cases import Case
from ujoint.errors import InputError, SolverError
from ujoint.rotations import rot_x as _rx
from ujoint.rotations import rot_y as _ry
from ujoint.rotations import rot_z as _rz
from ujoint.rotations import unit as _unit


class RigidExactHooke:
    """The rigid shaft of eqs 19-20 on an exact Hooke joint (module docstring)."""

    name = "rigid-exact-hooke"
    n_dof = 2
    dof_names = ("theta1", "theta2")

    def __init__(self, case: Case, cross_inertia: float | None = None):
        if case.load != "follower":
            raise InputError(f"{case.source}: rigid-exact-hooke has the follower load only, "
                             f"not load {case.load!r}")
        self.case = case
        self.cross_inertia = 0.01 * case.Jz if cross_inertia is None else float(cross_inertia)
        if not (math.isfinite(self.cross_inertia) and self.cross_inertia >= 0):
            raise InputError(f"cross_inertia must be finite and >= 0, got {cross_inertia!r}")
        self.D = (_ry(case.alpha0) @ _rx(case.delta0)).T
        self.K = self.D[:, 2]
        a1 = self.D[:, 0]
        z = np.array([0.0, 0.0, 1.0])
        a2 = _unit(np.cross(z, a1))
        C = np.column_stack([a1, a2, np.cross(a1, a2)])
        self.C0 = self.D.T @ C          # cross relative to the driving shaft at theta1 = 0
        self.S0 = C.T                   # shaft (identity at t = 0) relative to the cross

    # ---- kinematics ----------------------------------------------------------------------
    def frames(self, t, th1, th2, Omega):
        """(R_d, R_c, R_s) at time t (s) and joint angles (rad)."""
        Rd = self.D @ _rz(Omega * t)
        Rc = Rd @ _rx(th1) @ self.C0
        Rs = Rc @ _ry(th2) @ self.S0
        return Rd, Rc, Rs

    def nominal_ratio(self, phi):
        """Speed ratio omega / Omega of the undeflected driven shaft at driving angle phi."""
        a1 = self.D @ _rz(phi) @ np.array([1.0, 0.0, 0.0])
        z = np.array([0.0, 0.0, 1.0])
        a2 = _unit(np.cross(z, a1))
        r = np.linalg.solve(np.column_stack([a1, -a2, -z]), -self.K)
        return float(r[2])

    # ---- dynamics ------------------------------------------------------------------------
    def rhs(self, nu: float, gamma: float):
        """f(tau, x) of the first-order system in tau = Omega t."""
        c = self.case
        Omega = nu * c.omega0
        T0 = c.torque(gamma)
        l = c.length
        Ib = np.diag([c.J, c.J, c.Jz])
        ic = self.cross_inertia
        K = self.K
        kx, ky, cx, cy = c.kx, c.ky, c.cx, c.cy

        def f(tau, x):
            t = tau / Omega
            th1, th2 = x[0], x[1]
            d1, d2 = x[2] * Omega, x[3] * Omega  # rad/s
            Rd, Rc, Rs = self.frames(t, th1, th2, Omega)
            a1 = Rd[:, 0]
            a2 = Rc[:, 1]
            k = Rs[:, 2]
            wc = Omega * K + d1 * a1
            ws = wc + d2 * a2
            # accelerations without the theta'' terms
            ac_r = d1 * np.cross(Omega * K, a1)
            as_r = ac_r + d2 * np.cross(wc, a2)
            Ig = Rs @ Ib @ Rs.T
            # Kane: partial angular velocities (cross: a1, 0; shaft: a1, a2)
            G = np.column_stack([a1, a2])
            M = G.T @ Ig @ G
            M[0, 0] += ic * (a1 @ a1)
            rest_s = Ig @ as_r + np.cross(ws, Ig @ ws)
            rest_c = ic * ac_r  # isotropic: w x (ic w) = 0
            p = l * k
            v = np.cross(ws, p)
            F = np.array([-kx * p[0] - cx * v[0], -ky * p[1] - cy * v[1], 0.0])
            T_L = T0 / self.nominal_ratio(Omega * t)
            moment = np.cross(p, F) - T_L * k
            Q = G.T @ moment - G.T @ rest_s - np.array([a1 @ rest_c, 0.0])
            dd = np.linalg.solve(M, Q)  # rad/s^2
            return np.array([x[2], x[3], dd[0] / Omega**2, dd[1] / Omega**2])

        return f

    # ---- the lateral state and its half-turn map -------------------------------------------
    def lateral(self, x, tau, nu):
        """``z = (p_x, p_y, p_x', p_y') / l`` of the bearing end (' = d/dtau) for state x."""
        Omega = nu * self.case.omega0
        Rd, Rc, Rs = self.frames(tau / Omega, x[0], x[1], Omega)
        k = Rs[:, 2]
        w = Omega * self.K + x[2] * Omega * Rd[:, 0] + x[3] * Omega * Rc[:, 1]
        kd = np.cross(w, k) / Omega
        return np.array([k[0], k[1], kd[0], kd[1]])

    def state(self, z, tau, nu, guess=(0.0, 0.0)):
        """The joint state x whose bearing end is at ``z`` (inverse of :meth:`lateral`):
        Newton on the joint angles from ``guess``, then the rates by least squares."""
        Omega = nu * self.case.omega0
        t = tau / Omega
        th = np.array(guess, dtype=float)
        for _ in range(50):
            _, _, Rs = self.frames(t, th[0], th[1], Omega)
            r = Rs[:2, 2] - z[:2]
            if np.max(np.abs(r)) < 1e-15:
                break
            J = np.empty((2, 2))
            for j in range(2):
                e = np.zeros(2)
                e[j] = 1e-7
                _, _, Rp = self.frames(t, *(th + e), Omega)
                _, _, Rm = self.frames(t, *(th - e), Omega)
                J[:, j] = (Rp[:2, 2] - Rm[:2, 2]) / 2e-7
            th = th - np.linalg.solve(J, r)
        else:
            raise SolverError(f"{self.case.name}, {self.name}: no joint angles put the shaft "
                              f"axis at {z[:2]} at tau = {tau:g}")
        Rd, Rc, Rs = self.frames(t, th[0], th[1], Omega)
        a1, a2, k = Rd[:, 0], Rc[:, 1], Rs[:, 2]
        # k' = w x k with w = K + th1' a1 + th2' a2 (per unit tau): solve for th'
        kz = -(k[0] * z[2] + k[1] * z[3]) / k[2]  # |k| = 1
        kd = np.array([z[2], z[3], kz])
        A = np.column_stack([np.cross(a1, k), np.cross(a2, k)])
        rates = np.linalg.lstsq(A, kd - np.cross(self.K, k), rcond=None)[0]
        return np.array([th[0], th[1], rates[0], rates[1]])

    def half_turn_map(self, nu: float, gamma: float, rtol: float, atol: float):
        """``P(z)``: the bearing-end state after half a driving turn (tau = pi), the period
        of the lateral motion. Used by :func:`.orbit.orbit_multipliers` in place of the
        joint states, whose own period is a full turn: over a full turn the map of a
        principal zone has a multiplier near +1, and the search for the steady motion slid
        onto the large 2 pi-periodic resonance (11 deg in the laboratory's zone II)."""
        f = self.rhs(nu, gamma)
        where = f"{self.case.name}, {self.name}, nu = {nu:g}, Gamma = {gamma:g}"
        def P(z):
            x0 = self.state(z, 0.0, nu)
            sol = solve_ivp(f, (0.0, math.pi), x0, method="DOP853", rtol=rtol, atol=atol)
            if not sol.success:
                raise SolverError(f"{where}: half-turn integration failed: {sol.message}")
            return self.lateral(sol.y[:, -1], math.pi, nu)

        return P
