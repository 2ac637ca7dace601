"""Flexible Rayleigh shaft by Galerkin's method (eqs 29-31), N terms per plane.

States q = (F_1..F_N, G_1..G_N) with ``U = sum Phi_i F_i`` (x plane) and
``V = sum Psi_i G_i`` (y plane), U = u/l, V = v/l. Built from the Appendix A coefficients
of :mod:`galerkin` exactly as eq 31 (torque group Gamma1 = 2 Gamma / 3 with J = m l^2 / 3).

``rotary``:

* ``"paper"`` (the default with ``torque_form="paper"``): the rotary-inertia and
  gyroscopic matrices are the Appendix A
  integrals ``int A_m B_i''`` of the strong form with the Euler-Bernoulli end conditions.
  For a rigid rotation (``Phi = Z``) these integrals vanish, so the rotary and gyroscopic
  inertia of the shaft's rigid-body motion is lost.
* ``"consistent"`` (the default with ``torque_form="consistent"``): the weak form
  ``-int A_m' B_i'`` of a Rayleigh beam with its own natural end condition; its rigid-body
  limit has the gyroscopic term ``eta nu^2`` of eq 21, and it is what the Rayleigh Exudyn
  beam and the finite-element shaft converge to (automotive tube: the printed form puts the
  first bending pair 0.6 % high and its torque-flutter rate 7 % low).

Both groups are of order eta ~ 1e-5..1e-3 and move the paper's frequencies by < 1e-4.

The case's idealization sets the span torque form and the load (derivation in
docs/torque.md) and, at an angled joint under a load law that leaves the shaft's spin
inertia to the joint, the root spin coupling of :mod:`.root_spin` (with elastic torsion:
torsional coordinates after the lateral ones):

* ``"consistent"``: the span torque enters with the sign that the joint moment of eqs 26-27
  (and eq 21) requires: the joint drives the shaft with ``+T0`` about z, so the torque
  carried across a section from the bearing side is ``-T0 p1``. Written in the weak form
  ``-Gamma1 int Phi_m'' Psi_i'`` (x rows) and ``+Gamma1 int Psi_m'' Phi_i'`` (y rows), plus
  the end terms of the joint's axial torque ``T0 p1 t(0)`` (eqs 26-27 are components in the
  axes that tilt with the shaft end) and of the load at Z = 1: ``follower`` (along the
  deformed tangent), ``semitangential`` (half the follower's lateral part) or ``axial``
  (none). For the follower load it is eq 31 with the sign of its ``beta`` terms reversed.
* ``"paper"``: eqs 23-24 / 31 as printed (follower load only), for the reproduction.

Material (Kelvin-Voigt) damping ``shaft.material_damping_ratio = zeta_m`` (bending moment
``EI (kappa + mu d kappa/dt)`` in the frame spinning with the shaft, ``mu Omega0 = 2 zeta_m``):
a damping matrix ``2 zeta_m nu X2 int A'' B''`` and the circulatory stiffness
``2 zeta_m nu p2 X2 [[0, int Phi'' Psi''], [-int Psi'' Phi'', 0]]`` (rotating damping).

Rigid-limit map used in the comparisons: ``beta ~ U(1) = sum F_i``,
``gamma ~ -V(1) = -sum G_i`` (normalized functions are 1 at Z = 1).
"""

from __future__ import annotations

import numpy as np

from ujoint.cases import LOAD_TANGENT_SHARE, Case
from ujoint.errors import InputError
from ujoint.models import FLEXIBLE

from .galerkin import Coefficients, coefficients, mode_shape
from .kinematics import SPEED_RATIO_FORMS
from .root_spin import LINEAR_IMPLEMENTS, RootSpin
from .system import LinearModel, PeriodicCoefficients

ROTARY_FORMS = ("paper", "consistent")


class FlexibleLinear(LinearModel):
    """Eq 31 with ``terms`` Galerkin functions per plane."""

    name = FLEXIBLE

    def __init__(self, case: Case, terms: int = 3, speed_ratio: str = "exact",
                 rotary: str | None = None):
        if isinstance(terms, bool) or not isinstance(terms, (int, np.integer)) or terms < 1:
            raise InputError(f"terms must be an integer >= 1, got {terms!r}")
        if speed_ratio not in SPEED_RATIO_FORMS:
            raise InputError(f"speed_ratio must be one of {SPEED_RATIO_FORMS}, got {speed_ratio!r}")
        LINEAR_IMPLEMENTS.check(self.name, case)
        torque_form, load = case.torque_form, case.load
        if rotary is None:  # one consistent model, or the paper's as printed
            rotary = "paper" if torque_form == "paper" else "consistent"
        if rotary not in ROTARY_FORMS:
            raise InputError(f"rotary must be one of {ROTARY_FORMS}, got {rotary!r}")
        if torque_form == "paper" and load != "follower":
            raise InputError(f"{case.source}: load {load!r} needs torque_form 'consistent': "
                             "eqs 23-24 as printed are the paper's follower-torque model only")
        self.torque_form, self.load = torque_form, load
        self.case = case
        self.terms = int(terms)
        self.spin = RootSpin(case)
        self.n_base = 2 * self.terms
        self.n_dof = self.n_base + self.spin.extra
        self.speed_ratio = speed_ratio
        self.rotary = rotary
        self.coef: Coefficients = coefficients(case.kx_beam, case.ky_beam, self.terms)
        self.dof_names = tuple(f"F{i + 1}" for i in range(terms)) + tuple(
            f"G{i + 1}" for i in range(terms)
        ) + self.spin.dof_names()

    def refined(self) -> "FlexibleLinear":
        """The same model with two more Galerkin terms per plane (to see which results are
        converged)."""
        return FlexibleLinear(self.case, self.terms + 2, speed_ratio=self.speed_ratio,
                              rotary=self.rotary)

    def _lambdas(self):
        k = self.coef
        lams = (k.lambda1, k.lambda2, k.lambda3, k.lambda4)
        if self.rotary == "paper":
            return lams
        return tuple(l - b for l, b in zip(lams, (k.bnd1, k.bnd2, k.bnd3, k.bnd4)))

    def coefficients(self, nu, gamma):
        c, k = self.case, self.coef
        l1, l2, l3, l4 = self._lambdas()
        n = self.terms
        Z = np.zeros((n, n))
        g1 = c.gamma1(float(gamma))
        a0, d0 = c.alpha0, c.delta0
        blk = np.block
        pc = PeriodicCoefficients(
            M=nu**2 * blk([[k.gamma1 - c.X3 * l1, Z], [Z, k.gamma2 - c.X3 * l2]]),
            C0=nu * (blk([[c.d1 * k.xi1, Z], [Z, c.d2 * k.xi2]])
                     + 2.0 * c.material_damping_ratio * c.X2
                     * blk([[k.kappa11, Z], [Z, k.kappa22]])),
            Cp=nu**2 * c.X4 * blk([[Z, -l3], [l4, Z]]),
            K0=blk([[c.X2 * k.alpha1, g1 * k.delta3], [-g1 * k.delta2, c.X2 * k.alpha2]]),
            Kp=g1 * self._torque_matrix(),
            Kr=2.0 * c.material_damping_ratio * nu * c.X2 * blk([[Z, k.kappa12], [-k.kappa21, Z]]),
            Ks=g1 * blk([[k.delta1, Z], [Z, -k.delta4]]),
            Kc=g1 * blk([[Z, -k.delta3], [-k.delta2, Z]]),
            f0=0.5 * g1 * np.concatenate([d0 * k.dphi0, a0 * k.dpsi0]),
            fs=0.5 * g1 * np.concatenate([-a0 * k.dphi0, -d0 * k.dpsi0]),
            fc=0.5 * g1 * np.concatenate([-d0 * k.dphi0, a0 * k.dpsi0]),
            alpha0=a0,
            delta0=d0,
            speed_ratio=self.speed_ratio,
        )
        Zn = np.zeros(n)
        B = np.array([np.concatenate([k.dphi0, Zn]), np.concatenate([Zn, k.dpsi0])])
        return self.spin.augment(pc, nu, B, c.mass_per_length * c.length**3)

    def _torque_matrix(self):
        """The p1-weighted torque stiffness per unit Gamma1 (x rows F, y rows G)."""
        k, Z = self.coef, np.zeros((self.terms, self.terms))
        if self.torque_form == "paper":  # eq 31 as printed
            return np.block([[Z, k.beta1], [-k.beta2, Z]])
        f = LOAD_TANGENT_SHARE[self.load]
        # weak form: span -int Phi_m'' V' (x) and +int Psi_m'' U' (y); end terms
        # -M_y w'(end) / +M_x s'(end) of the joint's T0 p1 t(0) and of the load at Z = 1
        xg = -k.mu1 - np.outer(k.dphi0, k.dpsi0) + f * np.outer(k.dphi1, k.dpsi1)
        yf = k.mu2 + np.outer(k.dpsi0, k.dphi0) - f * np.outer(k.dpsi1, k.dphi1)
        return np.block([[Z, xg], [yf, Z]])

    def end_map(self):
        one, zero = np.ones(self.terms), np.zeros(self.terms + self.spin.extra)
        return np.array([np.concatenate([one, zero]),
                         np.concatenate([zero[:self.terms], one, zero[self.terms:]])])

    def shapes(self, stations, derivative: int = 0):
        """(Phi(Z), Psi(Z)) at the stations, shapes (N, P)."""
        Z = np.asarray(stations, dtype=float)
        if np.any((Z < 0) | (Z > 1)):
            raise InputError(f"stations must lie in [0, 1] (Z = z / l), got {list(Z)}")
        return (mode_shape(self.coef.Hx, Z, derivative), mode_shape(self.coef.Hy, Z, derivative))

    def observe(self, x, stations=(0.5, 1.0)):
        x = np.asarray(x)
        n = self.terms
        F, G = x[:n], x[n : 2 * n]
        phi, psi = self.shapes(stations)
        U, V = phi.T @ F, psi.T @ G
        out = {"gamma": -G.sum(axis=0), "beta": F.sum(axis=0)}
        for j, z in enumerate(np.asarray(stations, dtype=float)):
            out[f"U@{z:g}"] = self.case.length * U[j]
            out[f"V@{z:g}"] = self.case.length * V[j]
        return out


def start_state(model, gamma0: float, beta0: float) -> tuple:
    """A rigid-like start at rest: the first function of each plane carries the bearing-end
    angles (U's with beta, V's with -gamma, the rigid model's convention)."""
    x0 = np.zeros(2 * model.n_dof)
    x0[0], x0[model.terms] = beta0, -gamma0
    return tuple(x0)
