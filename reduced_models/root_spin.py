"""The spin that a tilt of the shaft's root drives at an angled joint, for the linear models.

At an angled joint the cross turns about the driving arm a1, which leans out of the shaft's
cross-section by ``chi`` (``sin chi = a1 . k``); so a tilt of the shaft's root also spins the
shaft, by ``c(tau) . d(u0', v0')`` (:func:`.kinematics.tilt_spin`, ``|c| = tan chi``). The
shaft's polar inertia then reacts on the root as a rotary inertia. Whether it does depends
on the load law (docs/idealization.md, "The tilt-spin coupling"):

* ``driving-torque`` (eq 18): the joint's moment is fixed by the driving torque, and the
  load absorbs the shaft's spin acceleration: no reaction on the lateral motion. The paper's
  models (eqs 21, 31) are exactly this.
* ``nominal-power``, ``constant`` (a prescribed load torque): the spin acceleration is the
  joint's to supply, through the moment about a1: a root rotary inertia. With rigid torsion
  it is ``Jz c c^T``; with elastic torsion the shaft's twist answers the root's spin like a
  rod fixed at the root and free at the load (the load torque is prescribed), whose dynamic
  inertia is ``Jz tan(kappa l) / (kappa l)``.
* ``measured-power``: the load is a torsional damper of ``-T0 / Omega`` on the end's spin, a
  torque-dependent damping that the linear models' form (damping independent of Gamma) does
  not carry: refused (:data:`UNSUPPORTED_LAWS`).

Averaging. ``c(tau) c(tau)^T`` has harmonics 0, 2 and 4 tau; the linear models keep its mean
(:func:`.kinematics.tilt_spin_mean`), which is exact for the modes whose frequencies lie far
from the parametric resonances of these harmonics (the tensor is of order ``eta tan^2 chi``
of the shaft's inertia: 1e-6 for the laboratory rod), and drop the velocity terms of its
time variation (their mean is zero). For elastic torsion the mean tensor is split into its
principal directions ``b_k = sqrt(lambda_k) v_k`` (at most two), each driving one copy of the
torsional rod, which reproduces the mean of ``c J_eff c^T`` when the rod's response does not
change over ``omega +- 2 Omega`` (Omega far below the torsion mode).

Each rod is ``torsion_modes`` fixed-free modes ``sin((2j - 1) pi z / 2 l)`` of the twist
relative to the root: mass ``I_p l / 2``, stiffness ``GJ ((2j - 1) pi / 2 l)^2 l / 2``,
coupling ``I_p 2 l / ((2j - 1) pi)`` to the root spin; the rigid part ``Jz (b . s')^2`` is
exact, and the truncation error of the dynamic inertia is the sum over the modes left out,
``Jz sum_j>n 2 / x_j^2 x^2 / (x_j^2 - x^2)`` (x_j = (2j - 1) pi / 2, x = kappa l): 0.2 % of it
with two modes at the laboratory rod's bending pair near nu_n = 18.4 (x = 0.76).
"""

from __future__ import annotations

import math
from dataclasses import fields, replace

import numpy as np

from ujoint.cases import LOAD_LAWS, Case
from ujoint.idealization import Implements

from .kinematics import tilt_spin_mean
from .system import PeriodicCoefficients

UNSUPPORTED_LAWS = ("measured-power",)
ABSORBING_LAWS = ("driving-torque",)
DEFAULT_TORSION_MODES = 3
# What the linear models (eq 21, eq 31, the FE shaft) implement of the idealization. They
# linearize about the undeflected shaft, to first order in the joint angles: the bearing
# laws are the same to that order, and so are the load laws' torques (they differ at
# O(Gamma angle^2), 3-14 % in the growth of the laboratory's zone I at 10/10 deg: use
# rigid-exact there); the laws' tilt-spin inertia, of order Jz omega^2 angle^2, which
# outweighs those torques on bending modes, is kept (this module).
LINEAR_IMPLEMENTS = Implements(
    {"driver": ("constant-speed",),
     "load_law": tuple(law for law in LOAD_LAWS if law not in UNSUPPORTED_LAWS)},
    why={"load_law": "the measured-power load is a torsional damper of -T0 / Omega, a "
                     "torque-dependent damping the linear models do not carry; use "
                     "rigid-exact or exudyn-rigid"})


class RootSpin:
    """The tilt-spin coupling of ``case`` for a linear model (module docstring).

    ``active``: False for a straight joint or a law whose load absorbs the spin;
    ``extra``: the number of torsional coordinates added (0 for rigid torsion)."""

    def __init__(self, case: Case, torsion_modes: int = DEFAULT_TORSION_MODES):
        self.case = case
        R = tilt_spin_mean(case.alpha0, case.delta0)
        self.active = case.load_law not in ABSORBING_LAWS and float(np.trace(R)) > 0.0
        self.mean = R
        self.elastic = self.active and case.torsion == "elastic"
        self.torsion_modes = int(torsion_modes) if self.elastic else 0
        lam, vec = np.linalg.eigh(R)
        keep = lam > 1e-12 * max(float(lam.max()), 1e-300)
        self.directions = (np.sqrt(lam[keep]) * vec[:, keep]).T if self.elastic else np.zeros((0, 2))
        self.extra = len(self.directions) * self.torsion_modes

    def dof_names(self) -> tuple:
        return tuple(f"twist{r + 1}.{j + 1}" for r in range(len(self.directions))
                     for j in range(self.torsion_modes))

    def describe(self) -> dict:
        return {"active": self.active, "torsion": self.case.torsion if self.active else None,
                "mean_tilt_spin": self.mean.tolist(), "torsion_modes": self.torsion_modes,
                "extra_dofs": self.extra}

    def rod(self):
        """(mass, stiffness, coupling) of one rod's fixed-free twist modes (SI: kg m^2,
        N m, kg m^2 per unit root spin)."""
        c = self.case
        l, Ip, GJ = c.length, c.polar_inertia_per_length, c.torsional_stiffness
        x = (2 * np.arange(1, self.torsion_modes + 1) - 1) * math.pi / 2.0
        return (np.full(len(x), 0.5 * Ip * l), 0.5 * GJ * x**2 / l, Ip * l / x)

    def torsion_nu(self, count: int = 3) -> np.ndarray:
        """At-rest frequencies (units of Omega0) of the rod's lowest ``count`` fixed-free
        twist modes, ``x_j sqrt(GJ / I_p) / l`` with ``x_j = (2j - 1) pi / 2``."""
        c = self.case
        x = (2 * np.arange(1, count + 1) - 1) * math.pi / 2.0
        return x * math.sqrt(c.torsional_stiffness / c.polar_inertia_per_length) / (
            c.length * c.omega0)

    def averaging_problem(self, nu: float, pair_nu: float) -> str | None:
        """None where the mean tilt-spin tensor describes a lateral mode of frequency
        ``pair_nu`` (units of Omega0) at speed ``nu``; otherwise why not, with the numbers.
        The tensor's harmonics 2 and 4 tau carry the mode's motion to ``pair_nu +- 2 nu``
        and ``+- 4 nu``; the elastic rod answers it with a dynamic inertia that must not
        change over that band, so no torsion mode may lie inside it. Measured on the tube
        example at its 6 / 4 deg joint: the second bending pair (5.03) against the torsion
        mode (5.66) at nu = 0.45 decays 5.8 % faster in the beam than in the averaged model,
        and agrees to 0.4 % when both have rigid torsion."""
        if not self.elastic:
            return None
        for nt in self.torsion_nu():
            if abs(nt - pair_nu) < 4.0 * nu:
                return (f"the torsion mode at nu_n = {nt:.4g} lies within 4 nu = {4 * nu:.3g} "
                        f"of the pair's {pair_nu:.4g}: the averaged tilt-spin coupling of the "
                        "linear models does not describe it at an angled joint")
        return None

    def augment(self, pc: PeriodicCoefficients, nu: float, B: np.ndarray,
                unit: float) -> PeriodicCoefficients:
        """``pc`` with the coupling added. ``B`` (2 x n): the model's root slopes (u0', v0')
        per coordinate; ``unit`` (kg m^2): the model's inertia unit, ``M = nu^2 M_phys /
        unit`` and ``K = K_phys / (unit Omega0^2)``."""
        if not self.active:
            return pc
        c = self.case
        n, e = pc.n_dof, self.extra
        Jz = c.Jz / unit
        M = np.zeros((n + e, n + e))
        M[:n, :n] = pc.M + nu**2 * Jz * (B.T @ self.mean @ B)
        K0 = np.zeros((n + e, n + e))
        K0[:n, :n] = pc.K0
        if e:
            m, k, g = self.rod()
            nt = self.torsion_modes
            for r, b in enumerate(self.directions):
                sl = slice(n + r * nt, n + (r + 1) * nt)
                M[sl, sl] = nu**2 * np.diag(m) / unit
                cpl = nu**2 * np.outer(B.T @ b, g) / unit
                M[:n, sl], M[sl, :n] = cpl, cpl.T
                K0[sl, sl] = np.diag(k) / (unit * c.omega0**2)

        def pad(A):
            out = np.zeros((n + e, n + e))
            out[:n, :n] = A
            return out

        def padv(v):
            return np.concatenate([v, np.zeros(e)])

        # every matrix and vector of the form padded (a term added to it later is padded
        # too: the 4 tau terms once were not), then the two this coupling writes
        grown = {f.name: (pad if v.ndim == 2 else padv)(v) for f in fields(pc)
                 if isinstance(v := getattr(pc, f.name), np.ndarray)}
        return replace(pc, **{**grown, "M": M, "K0": K0})
