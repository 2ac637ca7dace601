"""The small interface every reduced model implements, and the periodic-coefficient form.

All reduced models are written in the paper's dimensionless time ``tau = Omega t`` (one
driving revolution is ``2 pi``) with primes for d/dtau. A *linear* model returns, for a
speed ratio ``nu`` and torque group ``Gamma``, a :class:`PeriodicCoefficients`:

    M q'' + (C0 + p2(tau) Cp) q' + (K0 + p1(tau) Kp + p2(tau) Kr + sin 2tau Ks + cos 2tau Kc) q
        = f0 + sin 2tau fs + cos 2tau fc

which is eq 21 (rigid) or eq 31 (flexible) term by term; a model may add
``sin 4tau K4s + cos 4tau K4c`` (zero unless given: the square of a 2tau coupling in a
Hessian, :mod:`.driveline_lateral`). ``Kr`` is the circulatory
stiffness of rotating (material, Kelvin-Voigt) damping, proportional to the spin
``Omega p2``: it is not in the paper and is zero unless a case sets
``shaft.material_damping_ratio``.

Scaling with the speed ratio (every model obeys it; the stability charts rely on it):
M ~ nu^2, C0 ~ nu, Cp ~ nu^2, Kr ~ nu, K0, Kp, Ks, Kc independent of nu, and every
K matrix affine in Gamma. The coefficient period is pi
(half a driving revolution) for every speed-ratio form. Analyses need nothing else:

* natural frequencies and flutter use :meth:`PeriodicCoefficients.constant` (eqs 35-37);
* Floquet analysis uses :meth:`PeriodicCoefficients.state_matrix`;
* direct integration uses :meth:`Model.rhs` (linear models get it from the coefficients,
  the non-linear model writes its own).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Protocol, Sequence

import numpy as np

from ujoint.cases import Case

from .kinematics import speed_ratios

PERIOD = np.pi  # period of every coefficient in tau


@dataclass(frozen=True)
class PeriodicCoefficients:
    """Second-order periodic form of a linear reduced model (see module docstring)."""

    M: np.ndarray
    C0: np.ndarray
    Cp: np.ndarray
    K0: np.ndarray
    Kp: np.ndarray
    Ks: np.ndarray
    Kc: np.ndarray
    f0: np.ndarray
    fs: np.ndarray
    fc: np.ndarray
    alpha0: float
    delta0: float
    speed_ratio: str = "exact"
    Kr: np.ndarray | None = None  # None: no rotating damping
    K4s: np.ndarray | None = None  # None: no 4 tau harmonic
    K4c: np.ndarray | None = None

    def __post_init__(self):
        for name in ("Kr", "K4s", "K4c"):
            if getattr(self, name) is None:
                object.__setattr__(self, name, np.zeros_like(self.K0))

    @property
    def n_dof(self) -> int:
        return self.M.shape[0]

    def at(self, tau):
        """(C, K, f) at ``tau`` (scalar or 1-D array; arrays gain a leading axis)."""
        tau = np.asarray(tau, dtype=float)
        p1, p2 = speed_ratios(tau, self.alpha0, self.delta0, self.speed_ratio)
        s, c = np.sin(2.0 * tau), np.cos(2.0 * tau)
        e = (...,) + (None, None)
        C = self.C0 + p2[e] * self.Cp
        K = self.K0 + p1[e] * self.Kp + p2[e] * self.Kr + s[e] * self.Ks + c[e] * self.Kc \
            + np.sin(4.0 * tau)[e] * self.K4s + np.cos(4.0 * tau)[e] * self.K4c
        f = self.f0 + s[..., None] * self.fs + c[..., None] * self.fc
        return C, K, f

    def constant(self):
        """(M, C, K) of eqs 35-37: p1 = p2 = 1 and the 2tau terms dropped."""
        return self.M, self.C0 + self.Cp, self.K0 + self.Kp + self.Kr

    def state_matrix(self, tau):
        """First-order A(tau) for x = (q, q'); shape (..., 2n, 2n)."""
        n = self.n_dof
        C, K = self.at(tau)[:2]
        Minv = np.linalg.inv(self.M)
        A = np.zeros(np.shape(tau) + (2 * n, 2 * n))
        A[..., :n, n:] = np.eye(n)
        A[..., n:, :n] = -Minv @ K
        A[..., n:, n:] = -Minv @ C
        return A

    def forcing_state(self, tau):
        """First-order forcing g(tau) with x' = A x + g; shape (..., 2n)."""
        n = self.n_dof
        f = self.at(tau)[2]
        g = np.zeros(np.shape(tau) + (2 * n,))
        g[..., n:] = np.linalg.solve(self.M, f[..., None])[..., 0]
        return g


class Model(Protocol):
    """What an analysis may ask of any reduced model."""

    case: Case
    name: str
    n_dof: int

    def rhs(self, nu: float, gamma: float) -> Callable[[float, np.ndarray], np.ndarray]:
        """f(tau, x) with x' = f(tau, x), x = (q, q'), for scipy's integrators."""

    def observe(self, x: np.ndarray, stations: Sequence[float]) -> dict[str, np.ndarray]:
        """Physical outputs of states x (shape (2n, T)): angles in rad or lengths in m."""


class LinearModel:
    """Base class of the linear models: everything follows from :meth:`coefficients`."""

    case: Case
    name: str
    n_dof: int
    speed_ratio: str
    dof_names: tuple  # names of the coordinates q (e.g. "gamma", "F1", "v3", "mode2")

    def coefficients(self, nu: float, gamma: float) -> PeriodicCoefficients:  # pragma: no cover
        raise NotImplementedError

    def end_map(self) -> np.ndarray:  # pragma: no cover
        """2 x n matrix taking q to the bearing-end displacement (u/l, v/l), linearized."""
        raise NotImplementedError

    def constant_physical(self, nu, gamma):
        """(M, C, K) of eqs 35-37 in the time ``Omega0 t`` (eigenvalues in units of Omega0).

        Uses the scaling of the paper's form: M ~ nu^2, C0 ~ nu, Cp ~ nu^2 (gyroscopic),
        Kr ~ nu, K otherwise independent of nu, so nu = 0 (no spin) is allowed.
        """
        pc = self.coefficients(1.0, gamma)
        return pc.M, pc.C0 + nu * pc.Cp, pc.K0 + pc.Kp + nu * pc.Kr

    def rhs(self, nu, gamma, columns: int = 0):
        """f(tau, x) for x' = A(tau) x + g(tau).

        With ``columns = k > 0`` the state is a flattened (2n, k + 1) matrix ``[Y | y]``
        whose first k columns obey the homogeneous equation and whose last column carries
        the forcing: the form used to integrate a fundamental matrix and a particular
        solution together.
        """
        pc = self.coefficients(nu, gamma)
        n = pc.n_dof
        Minv = np.linalg.inv(pc.M)
        a0, d0, form = pc.alpha0, pc.delta0, pc.speed_ratio
        MC0, MCp = Minv @ pc.C0, Minv @ pc.Cp
        MK0, MKp, MKr, MKs, MKc = (Minv @ k for k in (pc.K0, pc.Kp, pc.Kr, pc.Ks, pc.Kc))
        # the 4 tau terms only where a model has them: every other model's rhs stays as it was
        quartic = [(w, Minv @ k) for w, k in ((np.sin, pc.K4s), (np.cos, pc.K4c)) if np.any(k)]
        g0, gs, gc = (Minv @ f for f in (pc.f0, pc.fs, pc.fc))
        shape = (2 * n, columns + 1) if columns else (2 * n,)

        def f(tau, x):
            x = x.reshape(shape)
            p1, p2 = speed_ratios(tau, a0, d0, form)
            s, c = np.sin(2.0 * tau), np.cos(2.0 * tau)
            q, qd = x[:n], x[n:]
            K = MK0 + p1 * MKp + p2 * MKr + s * MKs + c * MKc
            for w, MK4 in quartic:
                K = K + w(4.0 * tau) * MK4
            acc = -(MC0 + p2 * MCp) @ qd - K @ q
            force = g0 + s * gs + c * gc
            if columns:
                acc[:, -1] += force
            else:
                acc += force
            return np.concatenate([qd, acc]).ravel()

        return f
