"""Rigid driven shaft: linear model (eq 21) and non-linear model (eqs 19-20).

Coordinates q = (gamma, beta): the Euler angles of the shaft's moving frame (beta about y,
then gamma about x1; Fig 2). The bearing end sits at ``l (sin b cos g, -sin g, cos b cos g)``
in the undeflected frame xyz, so the lateral displacement there is ``u = l sin b cos g``,
``v = -l sin g``.

Errata applied (docs/errata.md): the beta equation's damping is ``C~x`` (eq 20 prints
``C~y``), and eq 21's ``C~y2, C~x2`` are ``C~y, C~x``.

The non-linear model uses the exact joint moment of :func:`kinematics.joint_moment`
(``M e_n`` with ``M e_n . K = T0`` and the exact crosspiece normal, no small-angle step),
so its Jacobian at the origin equals eq 21 exactly when alpha0 = delta0 = 0.
"""

from __future__ import annotations

import numpy as np

from ujoint.cases import LOAD_TANGENT_SHARE, Case
from ujoint.errors import InputError
from ujoint.idealization import Implements
from ujoint.models import RIGID_LINEAR, RIGID_NONLINEAR

from .kinematics import SPEED_RATIO_FORMS, joint_cosine, joint_moment, speed_ratios
from .root_spin import LINEAR_IMPLEMENTS, RootSpin
from .system import LinearModel, PeriodicCoefficients

_G = np.array([[0.0, 1.0], [-1.0, 0.0]])
NONLINEAR_IMPLEMENTS = Implements(
    {"driver": ("constant-speed",), "load_law": ("driving-torque",), "load": ("follower",)},
    why={"load_law": "eqs 19-20 take the driven spin from the undeflected joint and the "
                     "joint's moment from eq 18; the other laws need the deflected joint's "
                     "spin: use rigid-exact",
         "load": "eqs 19-20 have the follower load; use rigid-exact for the others"})


def _check_form(speed_ratio):
    if speed_ratio not in SPEED_RATIO_FORMS:
        raise InputError(f"speed_ratio must be one of {SPEED_RATIO_FORMS}, got {speed_ratio!r}")


def _observe_rigid(case: Case, x, stations):
    gamma, beta = np.asarray(x)[0], np.asarray(x)[1]
    out = {"gamma": gamma, "beta": beta}
    for z in stations:
        out[f"U@{z:g}"] = z * case.length * np.sin(beta) * np.cos(gamma)
        out[f"V@{z:g}"] = -z * case.length * np.sin(gamma)
    return out


class RigidLinear(LinearModel):
    """Eq 21. ``speed_ratio`` selects p2 (see :mod:`kinematics`); default exact.

    The case's load (``case.load``): the load torque at the bearing end. Eq 21 is the
    ``follower`` load (no lateral moment in the shaft's own axes). A load with the lateral
    part ``f`` times the follower's (``semitangential`` 1/2, ``axial`` 0; docs/torque.md)
    adds the moment ``(1 - f) T0 t_perp`` (t_perp = (beta, -gamma), the shaft's tilt), so
    the circulatory term ``Gamma [[0, 1], [-1, 0]]`` becomes ``(2 f - 1)`` times it: it
    vanishes for the conservative semitangential load and changes sign for the axial one.
    """

    name = RIGID_LINEAR
    n_dof = 2
    dof_names = ("gamma", "beta")

    def __init__(self, case: Case, speed_ratio: str = "exact"):
        _check_form(speed_ratio)
        LINEAR_IMPLEMENTS.check(self.name, case)
        self.case = case
        self.speed_ratio = speed_ratio
        self.load = case.load
        # the rigid shaft's torsion is quasi-static (its bearing modes lie far below torsion)
        self.spin = RootSpin(case.with_idealization(torsion="rigid"))

    def coefficients(self, nu, gamma):
        c = self.case
        a0, d0 = c.alpha0, c.delta0
        G = float(gamma)
        pc = PeriodicCoefficients(
            M=nu**2 * np.eye(2),
            C0=nu * np.diag([c.Cy_t, c.Cx_t]),
            Cp=nu**2 * c.eta * _G,
            K0=np.diag([c.Ky_t, c.Kx_t]) + (2.0 * LOAD_TANGENT_SHARE[self.load] - 1.0) * G * _G,
            Kp=np.zeros((2, 2)),
            Ks=G * np.array([[-1.0, 0.0], [0.0, 1.0]]),
            Kc=G * np.array([[0.0, 1.0], [1.0, 0.0]]),
            f0=G * np.array([-a0, d0]),
            fs=G * np.array([d0, -a0]),
            fc=G * np.array([-a0, -d0]),
            alpha0=a0,
            delta0=d0,
            speed_ratio=self.speed_ratio,
        )
        # root slopes (u0', v0') = (beta, -gamma)
        return self.spin.augment(pc, nu, np.array([[0.0, 1.0], [-1.0, 0.0]]), c.J)

    def end_map(self):
        return np.array([[0.0, 1.0], [-1.0, 0.0]])

    def observe(self, x, stations=(0.5, 1.0)):
        return _observe_rigid(self.case, x, stations)


class RigidNonlinear:
    """Eqs 19-20 with the exact joint moment, under the case's idealization.

    Bearing law (``case.bearing_law``): ``moving-axes`` is the law of eqs 9-12 (spring forces
    ``K l sin`` along the moving axes i2, j2); ``fixed-axes`` is a linear spring-damper
    acting along the fixed x, y axes on the actual bearing-end displacement
    ``(l sin b cos g, -l sin g)``. Both linearize to eq 21. The load law is the paper's
    (eq 18, ``driving-torque``): the joint's moment is ``T0 / (e_n . K)`` along the exact
    crosspiece normal and the driven spin is the undeflected joint's; the other laws need
    the spin of the deflected joint (``rigid-exact``).
    """

    name = RIGID_NONLINEAR
    n_dof = 2
    gamma_limit = np.radians(89.0)  # eq 20 divides by cos(gamma)
    joint_limit = np.radians(85.0)  # M = T0 / (e_n . K) grows without bound at 90 deg
    validity_message = ("the state left the model's domain (|gamma| -> 90 deg: Euler-angle "
                        "singularity, or total joint angle -> 90 deg: joint lock)")
    dof_names = ("gamma", "beta")

    def __init__(self, case: Case, speed_ratio: str = "exact"):
        _check_form(speed_ratio)
        NONLINEAR_IMPLEMENTS.check(self.name, case)
        self.case = case
        self.speed_ratio = speed_ratio
        self.bearing = "paper" if case.bearing_law == "moving-axes" else "fixed"

    def bearing_moment(self, nu, g, b, gd, bd):
        """Dimensionless bearing moment (x2, y2 components) on the shaft about O."""
        c = self.case
        cg, sg, cb, sb = np.cos(g), np.sin(g), np.cos(b), np.sin(b)
        if self.bearing == "paper":  # eqs 11-12 over J Omega0^2
            mx = -c.Ky_t * sg * cb - c.Cy_t * nu * gd
            my = -c.Kx_t * sb - c.Cx_t * nu * bd * cg
            return mx, my
        # End point r = (sb cg, -sg, cb cg) (units of l); velocity in d/dtau.
        rx, ry = sb * cg, -sg
        vx, vy = cb * cg * bd - sb * sg * gd, -cg * gd
        fx = -c.Kx_t * rx - c.Cx_t * nu * vx  # force x l / (J Omega0^2), along fixed x
        fy = -c.Ky_t * ry - c.Cy_t * nu * vy
        rz = cb * cg
        # moment r x F with F = (fx, fy, 0), then to x2y2z2 (Rm^T)
        Mx, My, Mz = -rz * fy, rz * fx, rx * fy - ry * fx
        mx2 = cb * Mx - sb * Mz
        my2 = sb * sg * Mx + cg * My + cb * sg * Mz
        return mx2, my2

    def validity(self, tau, x):
        """> 0 inside the model's domain; the integrator stops where it reaches 0."""
        g, b = x[0], x[1]
        cos_joint = joint_cosine(b, g, self.case.alpha0, self.case.delta0)
        return min(self.gamma_limit - abs(g), cos_joint - np.cos(self.joint_limit))

    def forces(self, tau, x, nu, gamma):
        """Right-hand sides of eqs 19 and 20 (moments), for a state x = (g, b, g', b')."""
        c = self.case
        g, b, gd, bd = x
        mjx, mjy, _ = joint_moment(tau, b, g, c.alpha0, c.delta0)
        mbx, mby = self.bearing_moment(nu, g, b, gd, bd)
        return 2.0 * gamma * mjx + mbx, 2.0 * gamma * mjy + mby

    def rhs(self, nu, gamma):
        c = self.case
        eta, form = c.eta, self.speed_ratio
        a0, d0 = c.alpha0, c.delta0
        nu2 = nu * nu

        def f(tau, x):
            g, b, gd, bd = x
            _, p2 = speed_ratios(tau, a0, d0, form)
            mx, my = self.forces(tau, x, nu, gamma)
            cg, sg = np.cos(g), np.sin(g)
            gdd = (mx - nu2 * ((1.0 - eta) * bd * bd * cg * sg + eta * bd * cg * p2)) / nu2
            bdd = (my - nu2 * ((eta - 2.0) * bd * gd * sg - eta * gd * p2)) / (nu2 * cg)
            return np.array([gd, bd, gdd, bdd])

        return f

    # ---- the compiled period map (the exact speed ratio) -----------------------------------
    def steps(self, nu: float, per: float = np.pi) -> int:
        """Fixed steps over ``per`` (tau) (:func:`._hooke_kernel.steps_for`)."""
        from . import _hooke_kernel as kern

        return kern.steps_for(self.case, nu, per)

    def parameters(self, nu: float, gamma: float) -> np.ndarray:
        """The compiled right-hand side's ``p`` (:data:`._hooke_kernel.EQS_19_20_P`)."""
        c = self.case
        return np.array([nu, gamma, c.eta, c.Kx_t, c.Ky_t, c.Cx_t, c.Cy_t, c.alpha0, c.delta0,
                         0.0 if self.bearing == "paper" else 1.0])

    def fixed_step_map(self, nu: float, gamma: float, steps=None):
        """``P(X)``: every row of X integrated over one period pi of eqs 19-20 with
        :meth:`steps` fixed DOP853 steps, compiled (:func:`._hooke_kernel.eqs_19_20`); None where the
        speed ratio is not the exact one (the Python right-hand side serves the others)."""
        if self.speed_ratio != "exact":
            return None
        from . import _hooke_kernel as kern

        n = self.steps(nu) if steps is None else int(steps)
        p, eye = self.parameters(nu, gamma), np.eye(3)
        where = f"{self.case.name}, {self.name}, nu = {nu:g}, Gamma = {gamma:g}"
        return lambda X: kern.flow(kern.EQS_19_20, X, 0.0, np.pi, n, p, eye, eye, eye, where)

    def observe(self, x, stations=(0.5, 1.0)):
        return _observe_rigid(self.case, x, stations)


def start_state(model, gamma0: float, beta0: float) -> tuple:
    """The state (gamma, beta, gamma', beta') of eqs 19-21 at rest at the bearing-end angles."""
    return (float(gamma0), float(beta0), 0.0, 0.0)
