"""A rigid shaft on an exact Hooke joint (``rigid-exact``): two joint angles, Kane's
equations, no small-angle step, every load and bearing law of the idealization.

Eqs 19-20 take the driven spin from the *undeflected* joint and the joint's moment from
eq 18 (the paper's load law); eq 21 linearizes them about the undeflected shaft. This model
has neither simplification and implements every law the multibody model has, so that a
user's angled machine gets the right answer from the reduced family without Exudyn, and so
that each Exudyn law has an independent counterpart under the same law.

Kinematics (the global frame is the undeflected driven frame xyz of the paper, Fig 2; the
driving axis ``K`` and the driving arm at ``t = 0`` are those of
``R0 = Ry(alpha0) Rx(delta0)``, ``D = R0^T`` with columns ``a1(0), K x a1(0), K``):

* driving shaft ``R_d(t) = D Rz(Omega t)`` (constant speed); its arm ``a1 = R_d e_x``;
* cross ``R_c = R_d Rx(theta1) C0``: it turns about ``a1`` by ``theta1``; its second arm
  ``a2 = R_c e_y`` (``C0`` puts ``a2 = unit(z x a1)`` at ``t = 0``, ``theta = 0``);
* driven shaft ``R_s = R_c Ry(theta2) S0``: it turns about ``a2`` by ``theta2``; its axis
  ``k = R_s e_z`` (``S0``: the undeflected shaft at ``t = 0``).

The generalized coordinates are the joint angles (both the shaft's two lateral freedoms
and, through the joint, its spin). Angular velocities ``w_c = Omega K + theta1' a1``,
``w_s = w_c + theta2' a2``. Kane's equations about the fixed joint centre O: for each
coordinate, the partial angular velocities (cross: ``a1``, 0; shaft: ``a1``, ``a2``) dotted
into the inertia torques ``I alpha + w x I w`` equal the active moments: the shaft
``diag(J, J, Jz)`` about O in its own frame, the cross isotropic (``cross_inertia``, default
1 % of Jz, as the Exudyn model's). Active moments about O:

* bearing force at the end ``p = l k``: ``fixed-axes``, ``F = -(kx p_x + cx p_x', ky p_y +
  cy p_y', 0)``; ``moving-axes``, eqs 9-10 along the moving axes i2, j2 of the Euler angles
  (beta, gamma) of k;
* load torque ``-T_L d`` with ``d`` = ``k`` (follower), ``z`` (axial) or
  ``(k + z) / (1 + k.z)`` (semitangential: the moment of a second Hooke joint to a load of
  fixed axis z on average, whose component along k is T_L and whose lateral part is half
  the follower's);
* ``T_L`` by the load law: ``nominal-power`` ``T0 / p2(Omega t)`` (``p2`` of the undeflected
  joint), ``constant`` ``T0``, ``measured-power`` ``T0 Omega / (w_s . d)``, or
  ``driving-torque`` (eq 18): ``T_L`` is a third unknown, fixed by the driving torque
  ``T_d = K . dH/dt - K . M_bearing + T_L K . d = T0`` (the angular momentum balance of cross
  and shaft about the driving axis), so the load absorbs the shaft's spin inertia.

The compiled right-hand side is :mod:`._hooke_kernel`.

Period map. The joint angles of the undeflected shaft repeat only after a full driving turn
(a half turn flips the cross-piece's arms), but the machine is symmetric under a half turn:
the joint state ``x`` at ``tau`` and ``S(x) = -x - o`` at ``tau + pi`` (``o`` the joint angles'
offset, constant, from the undeflected shaft's joint angles at ``pi``) put the shaft in the
same lateral state. So the lateral period map in joint coordinates is
``P(x) = S(Phi_pi(x))``, and its multipliers are those of the lateral motion
(:meth:`fixed_step_map`, used by :mod:`.orbit`).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ujoint.cases import BEARING_LAWS, LOAD_LAWS, LOAD_TYPES, Case
from ujoint.errors import InputError, SolverError
from ujoint.idealization import Implements
from ujoint.models import RIGID_EXACT
from ujoint.rotations import rot_x as _rx
from ujoint.rotations import rot_y as _ry
from ujoint.rotations import rot_z as _rz
from ujoint.rotations import unit as _unit

from . import _hooke_kernel as kern
from ._tableau import A as _A
from ._tableau import B as _B
from ._tableau import C as _C

# the rigid shaft's torsion is rigid by construction; "elastic" is accepted in its
# quasi-static limit (see RigidExactHooke.validity): the bearing modes lie far below torsion
IMPLEMENTS = Implements({"driver": ("constant-speed",), "torque_form": ("consistent", "paper")})


class RigidExactHooke:
    """The rigid shaft of eqs 19-20 on an exact Hooke joint (module docstring), under the
    case's idealization."""

    name = RIGID_EXACT
    n_dof = 2
    dof_names = ("theta1", "theta2")

    def __init__(self, case: Case, cross_inertia: float | None = None):
        IMPLEMENTS.check(self.name, case)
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
        self.C0 = np.ascontiguousarray(self.D.T @ C)  # cross relative to the driving shaft
        self.S0 = np.ascontiguousarray(C.T)           # shaft (identity at t = 0) rel. to cross
        self.D = np.ascontiguousarray(self.D)
        # joint angles of the undeflected shaft after half a turn: the symmetry's offset
        th = self._angles_for_axis(z, math.pi, np.zeros(2))
        self.offset = np.array([-th[0], -th[1], 0.0, 0.0])

    # ---- kinematics ----------------------------------------------------------------------
    def frames(self, tau, th1, th2):
        """(R_d, R_c, R_s) at driving angle tau (rad) and joint angles (rad)."""
        Rd = self.D @ _rz(tau)
        Rc = Rd @ _rx(th1) @ self.C0
        Rs = Rc @ _ry(th2) @ self.S0
        return Rd, Rc, Rs

    def _angles_for_axis(self, k, tau, guess):
        """Joint angles that put the shaft axis at ``k`` at driving angle tau (Newton)."""
        th = np.array(guess, dtype=float)
        for _ in range(50):
            r = self.frames(tau, *th)[2][:2, 2] - k[:2]
            if np.max(np.abs(r)) < 1e-15:
                return th
            J = np.empty((2, 2))
            for j in range(2):
                e = np.zeros(2)
                e[j] = 1e-7
                J[:, j] = (self.frames(tau, *(th + e))[2][:2, 2]
                           - self.frames(tau, *(th - e))[2][:2, 2]) / 2e-7
            th = th - np.linalg.solve(J, r)
        raise SolverError(f"{self.case.name}, {self.name}: no joint angles put the shaft axis "
                          f"at {k[:2]} at tau = {tau:g}")

    def lateral(self, x, tau):
        """``(p_x, p_y, p_x', p_y') / l`` of the bearing end (' = d/dtau) for joint state x."""
        Rd, Rc, Rs = self.frames(tau, x[0], x[1])
        k = Rs[:, 2]
        w = self.K + x[2] * Rd[:, 0] + x[3] * Rc[:, 1]
        kd = np.cross(w, k)
        return np.array([k[0], k[1], kd[0], kd[1]])

    def state(self, z, tau, guess=(0.0, 0.0)):
        """The joint state whose bearing end is at ``z`` (inverse of :meth:`lateral`)."""
        kx, ky = z[0], z[1]
        k = np.array([kx, ky, math.sqrt(max(1.0 - kx * kx - ky * ky, 0.0))])
        th = self._angles_for_axis(k, tau, guess)
        Rd, Rc, Rs = self.frames(tau, th[0], th[1])
        a1, a2 = Rd[:, 0], Rc[:, 1]
        kz = -(k[0] * z[2] + k[1] * z[3]) / k[2]
        kd = np.array([z[2], z[3], kz])
        A = np.column_stack([np.cross(a1, k), np.cross(a2, k)])
        rates = np.linalg.lstsq(A, kd - np.cross(self.K, k), rcond=None)[0]
        return np.array([th[0], th[1], rates[0], rates[1]])

    def at_rest(self):
        """The joint state of the undeflected shaft at tau = 0, its axis at rest (what a
        response "from rest" starts from; the zero joint state would set the axis moving)."""
        return self.from_bearing_angles(0.0, 0.0)

    def from_bearing_angles(self, gamma0, beta0, tau=0.0):
        """Joint state of the shaft turned rigidly to bearing-end angles (gamma, beta) of
        the paper's moving frame, its axis at rest (the steady rotation's joint rates)."""
        k = (math.sin(beta0) * math.cos(gamma0), -math.sin(gamma0))
        return self.state(np.array([k[0], k[1], 0.0, 0.0]), tau)

    # ---- the compiled right-hand side ----------------------------------------------------
    def parameters(self, nu: float, gamma: float) -> np.ndarray:
        c = self.case
        return np.array([nu * c.omega0, c.torque(gamma), c.length, c.J, c.Jz,
                         self.cross_inertia, c.kx, c.ky, c.cx, c.cy,
                         LOAD_LAWS.index(c.load_law), LOAD_TYPES.index(c.load),
                         BEARING_LAWS.index(c.bearing_law), c.alpha0, c.delta0], dtype=float)

    def rhs(self, nu: float, gamma: float):
        """f(tau, x) of the first-order system in tau = Omega t."""
        p = self.parameters(nu, gamma)
        D, C0, S0 = self.D, self.C0, self.S0

        def f(tau, x):
            return kern.evaluate(float(tau), np.asarray(x, dtype=float), p, D, C0, S0)[0]

        return f

    def steps(self, nu: float, per: float = math.pi) -> int:
        """Fixed steps over ``per`` (tau) (:func:`._hooke_kernel.steps_for`)."""
        return kern.steps_for(self.case, nu, per)

    def flow(self, nu, gamma, X0, t0, t1, steps=None):
        """Rows of X0 integrated from tau = t0 to t1 (compiled fixed-step DOP853)."""
        steps = self.steps(nu, t1 - t0) if steps is None else int(steps)
        return kern.flow(kern.HOOKE, X0, t0, t1, steps, self.parameters(nu, gamma), self.D,
                         self.C0, self.S0, f"{self.case.name}, {self.name}, nu = {nu:g}, "
                         f"Gamma = {gamma:g}")

    def fixed_step_map(self, nu: float, gamma: float, steps=None):
        """``P(X)``: the symmetric image of the state after half a driving turn (module
        docstring), for each row of X; ``steps`` fixed steps (default :meth:`steps`)."""
        def P(X):
            return -self.flow(nu, gamma, X, 0.0, math.pi, steps) - self.offset
        return P

    def response(self, nu, gamma, x0, revolutions, samples_per_rev=64):
        """(tau, states, [T_L, T_d, spin]) of a run from joint state ``x0``."""
        per = int(samples_per_rev)
        steps_rev = self.steps(nu, 2 * math.pi)
        every = max(1, int(math.ceil(steps_rev / per)))
        total = every * per * int(math.ceil(revolutions))
        t1 = 2 * math.pi * math.ceil(revolutions)
        T, X, Q = kern.trajectory(np.asarray(x0, dtype=float), 0.0, t1, total, every,
                                  self.parameters(nu, gamma), self.D, self.C0, self.S0,
                                  _A, _B, _C)
        return T, X, Q

    # ---- what the model is valid for -----------------------------------------------------
    def validity_report(self) -> dict:
        """The torsion of a rigid shaft is rigid; an ``elastic`` case is taken in the
        quasi-static limit, valid while the bearing modes lie far below the first torsion
        mode (the number that decides: their ratio)."""
        c = self.case
        nu_b = math.sqrt(max(c.Kx_t, c.Ky_t))
        nu_t = torsion_frequency(c)
        return {"bearing_over_torsion": nu_b / nu_t,
                "note": f"bearing modes at nu_n <= {nu_b:.3g}, first torsion mode "
                        f"{nu_t:.3g}: torsion quasi-static"}

    observes_time = True  # observe() needs the driving angle of every sample

    def observe(self, x, stations=(0.5, 1.0), tau=None, nu=None, gamma=None):
        """gamma, beta (the paper's bearing-end angles) and U, V at the stations from joint
        states (columns of x) at driving angles tau; with ``nu`` and ``gamma`` also the spin
        ratio ``spin`` (about the load axis, over Omega), the driving torque ``torque`` and
        the load torque ``load_torque`` (N m)."""
        xs = np.asarray(x, dtype=float)
        xs = xs.reshape(4, -1)
        taus = np.broadcast_to(np.zeros(1) if tau is None else np.asarray(tau, dtype=float),
                               xs.shape[1])
        k = np.array([self.frames(t, a, b)[2][:, 2] for t, a, b in zip(taus, xs[0], xs[1])]).T
        out = {"gamma": -np.arcsin(k[1]), "beta": np.arctan2(k[0], k[2])}
        for z in stations:
            out[f"U@{z:g}"] = z * self.case.length * k[0]
            out[f"V@{z:g}"] = z * self.case.length * k[1]
        if nu is not None and gamma is not None:
            p = self.parameters(nu, gamma)
            q = np.array([kern.evaluate(float(t), np.ascontiguousarray(xs[:, i]), p, self.D,
                                        self.C0, self.S0)[1:] for i, t in enumerate(taus)])
            out["spin"] = q[:, 2] / p[0]
            out["torque"] = q[:, 1]
            out["load_torque"] = q[:, 0]
        return out


def torsion_frequency(case: Case) -> float:
    """First torsion mode of the driven shaft, fixed at the joint and free at the load
    (a prescribed load torque), in units of Omega0: ``(pi / 2) sqrt(GJ / I_p) / l``."""
    Ip = case.polar_inertia_per_length
    return 0.5 * math.pi * math.sqrt(case.torsional_stiffness / Ip) / case.length / case.omega0


def reference_solution(model: RigidExactHooke, nu, gamma, x0, t1, rtol=1e-12):
    """The same equations by scipy's adaptive DOP853 (a check of the fixed-step flow)."""
    f = model.rhs(nu, gamma)
    sol = solve_ivp(f, (0.0, t1), np.asarray(x0, dtype=float), method="DOP853", rtol=rtol,
                    atol=1e-14)
    if not sol.success:
        raise SolverError(f"reference integration failed: {sol.message}")
    return sol.y[:, -1]


def start_state(model, gamma0: float, beta0: float) -> tuple:
    """The joint angles (at rest) of the bearing-end position (gamma0, beta0)."""
    return tuple(float(x) for x in model.from_bearing_angles(gamma0, beta0))
