"""A driveline's intermediate shafts bending between their two crosses, coupled to the
chain's torsion through the joints: the reduced family's lateral-torsional driveline.

The machine: the chain's torsion as :mod:`.torsion` builds it (lumped inertias and shaft
springs, :func:`ujoint.driveline_torsion.lumped_torsion`), and every shaft held by a cross at
each end (``support = "joints"``) bending in its own fixed frame ``F_i`` (columns x, y, its
axis z; :meth:`ujoint.driveline.Chain.frames`): Hermite finite elements of
:func:`.fe.span_matrices` (Rayleigh: rotary and gyroscopic inertia, the mean spin Omega),
pinned at both cross centres, its lowest ``modes`` at-rest modes kept. The span carries the
mean torque ``T0`` (the term ``T0 (dv'' u' - du'' v')`` of :mod:`.fe`).

The joint's moment (one law for both ends). A massless cross on ideal revolute joints
passes a moment with no component along either arm, so along ``a x b``; with ``b`` square to
the shaft's end tangent ``t`` and to ``a``, ``a x b`` lies along ``t - (a . t) a``, and the
moment's component along ``t`` is the torque. So the moment on the shaft is
``sigma T (t - (a . t) a) / (1 - (a . t)^2)``, where ``a`` is the **neighbour's** arm (the
shaft on the other side of the joint, whose axis is fixed), ``T`` the torque through the
joint and ``sigma = +1`` where the joint drives the shaft (its first end, z = 0) and ``-1``
where the shaft drives the joint (z = l). To first order in the end slope ``s = (u', v')``
and in the neighbour axis's tilt ``c`` (its lateral components over its axial one, in
``F_i``), with ``e`` the neighbour's arm projected on the shaft's section (unit), the
lateral moment is

    P = sigma T (s - e e^T (s - c)),

whose mean ``sigma T (s + c) / 2`` is the semitangential torque about the bisector of the
two axes. At z = 0 this is the paper's eqs 26-27 (the FE model's ``root="hooke"``,
:mod:`.fe`; the tests compare the matrices); at z = l it is the mirror the paper has no
need of. It enters the weak form as ``-du' P_y + dv' P_x`` (:mod:`.fe`). With a joint at each
end the span's torque term and the two ends' antisymmetric parts cancel (integration by
parts): the mean torque is conservative and the stiffness symmetric at every tau.

Torsion coupling. The spring across joint j stores ``V = k (g - x_q)^2 / 2``, ``g`` the
joint's output angle, now also a function of the shaft's end slope: ``dg / ds = G`` with
``G = -sigma J e e^T c`` (``J = [[0, 1], [-1, 0]]``), the part of the moment above that the
torque's change ``dT = k (dx_p + G . s - dx_q)`` carries. The Hessian of V gives the coupling
both ways (symmetric): ``k G`` against ``dx_p`` and ``-k G`` against ``dx_q``, ``k G G^T`` on
the slopes (all of the square of the kept ``G = G0 + Gc cos 2tau + Gs sin 2tau``, its
``4 tau`` part too, :func:`_square`), and ``T0 dG / dpsi`` against ``dx_p`` (the input turns the arm ``e``; for the joint
at z = l the arm is the output yoke's, turned by the input node through the joint). These
2 Omega couplings make the lateral-torsional combination zones at ``2 Omega = omega_whirl +
omega_torsion``.

Why the whole square: the spring ``k`` next to the joint stiffens as the shafts are cut
finer, and only the square lets the chain beyond turn with the joint's output at no cost
(at a frozen tau and no torque the stiffness condensed onto the bending is the bare shaft's;
a test). With the ``4 tau`` part dropped, the part left over was a ``4 Omega`` stiffness
``~ k`` that nothing relieved: a zone at half the bending frequency (1.2e-4 wide with one
element a shaft, 2.4e-4 with two, the same with no torque), which is gone.

Dropped: O(beta^2) in the coupling (the speed ratio ``g' = 1`` in it; ``G``'s own ``4 tau``
harmonic and ``e e^T``'s), the spin's 2 Omega fluctuation in the gyroscopic terms,
products of the torque with the slopes' static deflection (second order). Damping: the
torsion's (coupling, load); no material damping in the bending.

Units: the torsion's (:mod:`.torsion`): inertia ``J`` of the reference shaft, time
``Omega0 t``; the FE rows, written divided by ``rho A l^3 Omega0^2`` of their shaft, are
multiplied by ``rho A l^3 / J``.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import eigh

from ujoint.driveline_torsion import model_bending
from ujoint.errors import InputError
from ujoint.models import LATERAL, TORSION

from .fe import span_matrices
from .system import LinearModel, PeriodicCoefficients
from .torsion import HARMONIC_SAMPLES, TorsionLinear

_J = np.array([[0.0, 1.0], [-1.0, 0.0]])


def _harmonics(X, tau):
    """(mean, cos 2 tau, sin 2 tau) coefficients of samples X (N, ...) over a driver turn."""
    c, s = np.cos(2.0 * tau), np.sin(2.0 * tau)
    e = (slice(None),) + (None,) * (np.ndim(X) - 1)
    return X.mean(axis=0), 2.0 * (X * c[e]).mean(axis=0), 2.0 * (X * s[e]).mean(axis=0)


def _square(g0, gc, gs):
    """(mean, cos 2 tau, sin 2 tau, cos 4 tau, sin 4 tau) parts of g g^T for
    g = g0 + gc cos 2 tau + gs sin 2 tau: the square of the coupling the model keeps, all of
    it, so that the joint spring's energy stays a square (module docstring)."""
    o = np.outer
    return [o(g0, g0) + 0.5 * (o(gc, gc) + o(gs, gs)), o(g0, gc) + o(gc, g0),
            o(g0, gs) + o(gs, g0), 0.5 * (o(gc, gc) - o(gs, gs)), 0.5 * (o(gc, gs) + o(gs, gc))]


def end_law(sigma: float, e, c):
    """The joint's lateral law at one end of a shaft (module docstring), per unit torque,
    at the arm directions ``e`` (N, 2) (unit, in the shaft's section) and the neighbour's
    tilt ``c`` (2,): (stiffness on the end slope (N, 2, 2) in the weak form's left side,
    the forcing (N, 2) on its right side, G = dg/ds (N, 2), dG/dpsi (N, 2))."""
    e = np.asarray(e, float)
    ee = e[:, :, None] * e[:, None, :]
    ep = np.stack([-e[:, 1], e[:, 0]], axis=1)  # e turned a quarter about the axis
    dee = ep[:, :, None] * e[:, None, :] + e[:, :, None] * ep[:, None, :]
    K = -sigma * _J @ (np.eye(2) - ee)
    f = sigma * (ee @ c) @ _J.T  # rows: J (e e^T c)
    G = -f
    dG = -sigma * (dee @ c) @ _J.T
    return K, f, G, dG


class _Span:
    """One intermediate shaft's bending (module docstring): its modes, end slopes and ends."""

    def __init__(self, d, index, elements, modes, kin, tau, frames, springs, unit):
        s = d.shafts[index - 1]
        self.name, self.index = s.name, index
        rhoA = s.density * s.area
        w0 = d.omega0
        ref = rhoA * s.length ** 3 * w0 ** 2
        Ip = s.density * 2.0 * s.area_moment  # polar inertia per length
        X2 = s.youngs_modulus * s.area_moment / s.length / ref
        M, G, Kb, Kt, _ = span_matrices(elements, X2, 0.5 * Ip / (rhoA * s.length ** 2),
                                           Ip / (rhoA * s.length ** 2))
        ne = elements
        keep = np.setdiff1d(np.arange(4 * (ne + 1)), [0, 2, 4 * ne, 4 * ne + 2])
        k = np.ix_(keep, keep)
        lam = ref / unit  # the FE rows into the torsion's units
        w2, X = eigh(Kb[k], M[k])
        X = X[:, :modes]
        self.nu_n = np.sqrt(np.maximum(w2[:modes], 0.0))
        self.M, self.G = lam * X.T @ M[k] @ X, lam * X.T @ G[k] @ X
        self.Kb, self.Kt = lam * X.T @ Kb[k] @ X, X.T @ Kt[k] @ X
        rows = np.zeros((2, 2, 4 * (ne + 1)))
        rows[0, 0, 1], rows[0, 1, 3] = 1.0, 1.0  # (u', v') at z = 0
        rows[1, 0, 4 * ne + 1], rows[1, 1, 4 * ne + 3] = 1.0, 1.0  # at z = l
        self.slopes = rows[:, :, keep] @ X  # (end, 2, modes)
        self.mid = np.zeros((2, modes))  # (u, v) at midspan (m), for observe
        mid = 4 * (ne // 2)
        for plane in (0, 1):
            r = np.zeros(4 * (ne + 1))
            r[mid + 2 * plane] = s.length
            self.mid[plane] = r[keep] @ X if ne % 2 == 0 else np.nan
        F = frames[index]
        self.ends = []
        for end, (j, sigma, arm, nb) in enumerate(((index, 1.0, 0, index - 1),
                                                  (index + 1, -1.0, 1, index + 1))):
            a = kin.arms[j - 1][arm]  # (3, N): the neighbour's arm
            e = (F[:, :2].T @ a).T
            e /= np.linalg.norm(e, axis=1)[:, None]
            kn = frames[nb][:, 2]
            c = (F[:, :2].T @ kn) / (F[:, 2] @ kn)
            p, q, k, _, _ = next(sp for sp in springs if sp[3] == j)
            S = self.slopes[end]  # (2, modes)
            K, f, G, dG = end_law(sigma, e, c)
            # the law's (mean, cos 2 tau, sin 2 tau) parts on this shaft's modes, once: the
            # coefficients only scale them by the torque and the spring
            g = [S.T @ h for h in _harmonics(G, tau)]
            self.ends.append({
                "p": p, "q": q, "k": k / unit,
                "K": [S.T @ h @ S for h in _harmonics(K, tau)],  # per unit torque
                "GG": _square(*g),
                "f": [S.T @ h for h in _harmonics(f, tau)],  # per unit torque
                "G": g,
                "dG": [S.T @ h for h in _harmonics(dG, tau)]})


class DrivelineLateral(LinearModel):
    """The driveline's intermediate shafts bending, coupled to its torsion (module
    docstring). Coordinates: the torsion's (:class:`.torsion.TorsionLinear`), then each
    intermediate shaft's ``modes`` at-rest bending modes (``<shaft>.bend<k>``, mass-
    normalized in its FE mass)."""

    name = LATERAL

    def __init__(self, case, segments: int = 1, elements: int = 8, modes: int = 4):
        self.torsion = TorsionLinear(case, segments)
        for arg, v, lo in (("elements", elements, 2), ("modes", modes, 2)):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not lo <= v <= 200:
                raise InputError(f"model {self.name}: {arg} must be an integer in {lo}..200, "
                                 f"got {v!r}")
        if modes > 4 * elements - 2:
            raise InputError(f"model {self.name}: modes = {modes} exceeds the "
                             f"{4 * elements - 2} free coordinates of {elements} elements")
        held = model_bending(self.name, case, TORSION)
        self.case, self.segments = case, int(segments)
        self.elements, self.modes = int(elements), int(modes)
        self.speed_ratio = "exact"
        ch = case.chain()
        tau = np.linspace(0.0, 2.0 * math.pi, HARMONIC_SAMPLES, endpoint=False)
        kin = ch.kinematics(tau)
        unit = case.J * case.omega0 ** 2
        self.spans = [_Span(case, i, self.elements, self.modes, kin, tau, ch.frames(),
                            self.torsion._springs, unit) for i in held]
        nt = self.torsion.n_dof
        self._offset = [nt + self.modes * k for k in range(len(held))]
        self.n_base = self.modes * len(held)
        self.n_dof = nt + self.n_base
        self.dof_names = self.torsion.dof_names + tuple(
            f"{sp.name}.bend{k + 1}" for sp in self.spans for k in range(self.modes))

    def coefficients(self, nu, gamma):
        pt = self.torsion.coefficients(nu, gamma)
        nt, n = self.torsion.n_dof, self.n_dof
        d = self.case
        unit = d.J * d.omega0 ** 2
        tt = d.torque(gamma) / unit
        torsion = ("M", "C0", "Cp", "K0", "Kp", "Ks", "Kc")  # the torsion's terms
        A = {name: np.zeros((n, n)) for name in torsion + ("K4s", "K4c")}
        f = {name: np.zeros(n) for name in ("f0", "fs", "fc")}
        for name in torsion:
            A[name][:nt, :nt] = getattr(pt, name)
        for name in f:
            f[name][:nt] = getattr(pt, name)
        for sp, o in zip(self.spans, self._offset):
            b = slice(o, o + self.modes)
            A["M"][b, b] = nu ** 2 * sp.M
            A["Cp"][b, b] = nu ** 2 * sp.G
            A["K0"][b, b] = sp.Kb
            A["Kp"][b, b] = tt * sp.Kt
            for end in sp.ends:
                kk, H = end["k"], ("Kc", "Ks")
                # slope-slope: the joint's law times T0, and k G G^T (the torque's change)
                for name, h in zip(("Kp",) + H, end["K"]):
                    A[name][b, b] += tt * h
                for name, g in zip(("K0",) + H + ("K4c", "K4s"), end["GG"]):
                    A[name][b, b] += kk * g
                for name, v in zip(("f0", "fc", "fs"), end["f"]):
                    f[name][b] += tt * v
                # the couplings with the torsion: the Hessian of the joint spring's energy
                for name, g, dg in zip(("K0",) + H, end["G"], end["dG"]):
                    for node, row in ((end["p"], kk * g + tt * dg), (end["q"], -kk * g)):
                        if node is not None:
                            A[name][b, node] += row
                            A[name][node, b] += row
        return PeriodicCoefficients(**A, **f, alpha0=0.0, delta0=0.0)

    def end_map(self):
        """No bearing end: the crosses pin every bending shaft."""
        return np.zeros((2, self.n_dof))

    def observe(self, x, stations=()):
        x = np.asarray(x)
        out = self.torsion.observe(x[:self.torsion.n_dof])
        for sp, o in zip(self.spans, self._offset):
            q = x[o:o + self.modes]
            out[f"{sp.name}.u_mid"] = np.tensordot(sp.mid[0], q, axes=(0, 0))
            out[f"{sp.name}.v_mid"] = np.tensordot(sp.mid[1], q, axes=(0, 0))
        return out

    def describe(self) -> dict:
        return {**self.torsion.describe(), "dofs": list(self.dof_names),
                "elements": self.elements, "modes": self.modes,
                "bending_nu_n": {sp.name: sp.nu_n.tolist() for sp in self.spans}}
