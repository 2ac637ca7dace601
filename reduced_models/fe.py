"""Driven shaft as Hermite-cubic finite elements: a third model, independent of eqs 23-31.

Nothing here comes from :mod:`flexible` or :mod:`galerkin`; only the :class:`Case`
parameters are shared. The field equations are derived below from a linearized Kirchhoff
rod, the weak form is integrated by parts explicitly, and every end load enters as the
virtual work of its moment.

Frames and sign convention (stated once)
----------------------------------------
xyz fixed and right-handed, z along the undeflected shaft from the joint (z = 0) to the
bearing (z = l); u(z, t) along x, v(z, t) along y; the shaft spins at omega = Omega p2
about +z. Tangent t = (u', v', 1) (primes: d/dz in this docstring). **n(z), m(z) are the
force and moment exerted across the section z by the part z+ on the part z-.** An end
moment P applied to the shaft does the virtual work ``P . dtheta`` with the section's
rotation ``dtheta = (-dv', du', 0)``.

Constitutive law and torque
---------------------------
``m = EI (kappa + mu D kappa) - T t`` with ``kappa = t x t' = (-v'', u'', 0)``, Kelvin-Voigt
time mu (``D``: time rate seen in the frame spinning with the shaft,
``D kappa = kappa_t - omega z x kappa``), torsion rigid, and the torque sign from the
equilibrium of the segment [0, z]: the joint *drives*, its moment has the axial component
``+T`` (T = T0 p1 > 0), and ``M_joint + m(z) = 0`` gives ``m_z = -T``, hence the torque
part ``-T t`` of the internal moment. (At z = l, ``m(l) = L`` = the applied load moment,
whose axial part is ``-T``: consistent.) Inertia per length: ``rho A`` and a Rayleigh disc,
angular momentum ``h = I_d (-v_t', u_t', 0) + I_p omega t`` with ``I_d = I_p / 2``,
``I_p`` = case.polar_inertia_per_length. Balance laws ``n' = rho A r_tt``,
``m' + t x n = h_t``; with no axial force and the axial balance ``-T' = I_p omega_t`` (whose
``omega_t u'`` terms cancel those of ``h_t``, so p2' never appears) they give

    rho A u_tt - I_d u_tt'' - I_p omega v_t'' + EI (u'''' + mu u_t'''' + mu omega v'''') - T v''' = 0
    rho A v_tt - I_d v_tt'' + I_p omega u_t'' + EI (v'''' + mu v_t'''' - mu omega u'''') + T u''' = 0

(complex w = u + i v: ``rho A w_tt - I_d w_tt'' + i I_p omega w_t'' + EI (1 + mu d/dt -
i mu omega) w'''' + i T w''' = 0``: forward whirl stiffened by spin, internal damping
destabilizing above a critical speed, Greenhill ``T = 2 pi EI / l`` pinned-pinned).
The shear force is ``n_x = -m_y' + h_y,t``, ``n_y = m_x' - h_x,t``; the end moment conditions
are ``m(0) = -M_joint``, ``m(l) = L``; the bearing gives ``n(l) = (-kx u - cx u_t,
-ky v - cy v_t)`` along the fixed axes.

Weak form (per unit virtual displacements du, dv; integrated by parts twice, boundary
terms kept):

    int [rho A (du u_tt + dv v_tt) + I_d (du' u_tt' + dv' v_tt') + I_p omega (du' v_t' - dv' u_t')
         + EI (du'' u'' + dv'' v'') + EI mu (du'' u_t'' + dv'' v_t'') + EI mu omega (du'' v'' - dv'' u'')
         + T (dv'' u' - du'' v')] dz
    + [du (kx u + cx u_t) + dv (ky v + cy v_t)]_{z=l}
    + sum over both ends of (-du' P_y + dv' P_x) = 0,

with P the applied lateral end moment (``P = L`` at z = l, ``P = M_joint`` at z = 0).

End moments P (lateral components, fixed frame)
-----------------------------------------------
* load at z = l, resisting: follower ``L = -T (u', v')``; axial ``L = 0``; semitangential
  ``L = -T/2 (u', v')``. End term ``+T f (du' v' - dv' u')`` with f = 1, 0, 1/2.
* root torque (root="pinned"), driving: follower ``P = +T (u', v')``, axial 0,
  semitangential ``+T/2 (u', v')``: end term ``-T f (du' v' - dv' u')`` at z = 0.
* Hooke joint (root="hooke"): moving-frame components eqs 26-27 (T0 as printed)
  ``Mx2 = T0/2 [(d0 - v0') s2 - (a0 + u0') (1 + c2)]``,
  ``My2 = T0/2 [(d0 - v0') (1 - c2) - (a0 + u0') s2]``, ``Mz2 = T0 p1``, s2 = sin 2tau,
  c2 = cos 2tau, the moving frame tilted by beta = u0', gamma = -v0'. In the fixed frame
  ``M_joint = (Mx2 + T0 p1 u0', My2 + T0 p1 v0', T0 p1)``. Averaged over a revolution it is
  ``T0 ((u0' - a0)/2, (v0' + d0)/2, 1)``: along the bisector of the driving axis
  ``K = (-a0, d0, 1)`` and the end tangent, i.e. a semitangential torque about the
  driving axis (check passed). The ``T0 p1 u0'`` parts are a follower root torque (into Kp);
  ``-du0' My2 + dv0' Mx2`` gives, per unit T0/2 in rows/columns (u0', v0'):
  K0 = [[0, 1], [-1, 0]], Ks = [[1, 0], [0, -1]], Kc = [[0, -1], [-1, 0]] and the forcing
  f0 = (d0, a0), fs = (-a0, -d0), fc = (-d0, a0). Since the torque part of m is along t,
  the bending moment at the joint equals the moving-frame components: ``EI v''(0) = Mx2``,
  ``EI u''(0) = -My2`` (for either sign of the axial component).

Comparison with the paper: the joint terms above coincide with eqs 29-31 (delta_1..4 and
the forcing). The span torque term does not: eqs 23-24 (and 29-30) carry ``+T v'''`` in
the u equation and ``-T u'''`` in the v equation, the opposite of the equations above for
the torque ``+T0 p1`` that the joint moment of eqs 26-27 and eq 28 deliver (eq 31's
``p1 [[0, beta1], [-beta2, 0]]`` is minus this model's Kp). The printed signs belong to a
shaft whose internal torque is ``+T t``, i.e. a joint that *brakes* it.

Dimensionless form
------------------
Z = z / l, coordinates per node ``(u/l, u', v/l, v')`` (slopes are dimensionless), time
tau = Omega t = nu Omega0 t; the weak form is divided by ``rho A l^3 Omega0^2``. Groups:
X2 = EI / (rho A l^4 Omega0^2) (= 1/pi^4), Xd = I_d / (rho A l^2), Xp = I_p / (rho A l^2),
kappa_b = kx / (rho A l Omega0^2), dampers c / (rho A l Omega0), G1 = T0 / (rho A l^3 Omega0^2).
So M = nu^2 (N N + Xd N'N'), C0 = nu (dampers + mu Omega0 X2 N''N''), Cp = nu^2 Xp gyro,
Kr = nu mu Omega0 X2 [[0, S], [-S, 0]], K0 = X2 S + springs + G1 (joint), Kp = G1 (span +
end terms), Ks, Kc = G1 (joint), forcing G1 (joint): the scaling of :mod:`system`.

Modal reduction (``modes=m``): the m lowest modes of ``K(Gamma = 0, nu = 0) x = nu_n^2 M x``
(symmetric, undamped, non-gyroscopic; nu_n in units of Omega0), mass-normalized; every
matrix is projected on them. The default, ``modes="converged"``, keeps the lowest modes whose
at-rest frequency changes by less than :data:`CONVERGED` (0.1 %) when the mesh is doubled: the
higher ones are the mesh's, not the shaft's (16 elements: 12 of 64; their frequencies run to
hundreds of Omega0, where a follower torque makes them flutter at a tenth of the shaft's
own threshold and a fixed-step engine needs millions of steps per period).
``modes="all"`` keeps every nodal coordinate.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import eigh

from ujoint.cases import LOAD_TANGENT_SHARE, LOAD_TYPES, Case
from ujoint.errors import InputError
from ujoint.models import FE

from .kinematics import SPEED_RATIO_FORMS
from .root_spin import LINEAR_IMPLEMENTS, RootSpin
from .system import LinearModel, PeriodicCoefficients

ROOTS = ("hooke", "pinned", "clamped")
ROOT_TORQUES = LOAD_TYPES  # the same torque types, driving at z = 0
ENDS = ("bearing", "pinned", "free")
BEAM_THEORIES = ("rayleigh", "euler-bernoulli")
# a mode is converged when its at-rest frequency moves by less than this (relative) from
# the mesh to the mesh of twice the elements (Hermite cubics: the error falls as h^4)
CONVERGED = 1e-3
MODE_CHOICES = ("converged", "all")

_GAUSS = np.polynomial.legendre.leggauss(5)


def hermite(xi, h):
    """Hermite cubics on [0, 1] (dofs w1, w1', w2, w2' with ' = d/dZ) and their Z
    derivatives: (N, N', N'') of shape (4,) + xi.shape."""
    xi = np.asarray(xi, dtype=float)
    N = np.stack([1 - 3 * xi**2 + 2 * xi**3, h * (xi - 2 * xi**2 + xi**3),
                  3 * xi**2 - 2 * xi**3, h * (-xi**2 + xi**3)])
    d1 = np.stack([-6 * xi + 6 * xi**2, h * (1 - 4 * xi + 3 * xi**2),
                   6 * xi - 6 * xi**2, h * (-2 * xi + 3 * xi**2)]) / h
    d2 = np.stack([-6 + 12 * xi, h * (-4 + 6 * xi), 6 - 12 * xi, h * (-2 + 6 * xi)]) / h**2
    return N, d1, d2


def element_matrices(h):
    """int over one element of N N, N'N', N''N'' and N_i'' N_j' (5-point Gauss, exact)."""
    x, w = _GAUSS
    xi = 0.5 * (x + 1.0)
    wt = 0.5 * w * h
    N, d1, d2 = hermite(xi, h)

    def integral(a, b):
        return np.einsum("ig,jg,g->ij", a, b, wt)

    return integral(N, N), integral(d1, d1), integral(d2, d2), integral(d2, d1)


def span_matrices(ne: int, X2: float, Xd: float, Xp: float):
    """Nodal matrices of the span of a uniform spinning shaft in ``ne`` Hermite elements on
    Z = z / l in [0, 1], coordinates ``(u/l, u', v/l, v')`` per node, in the weak form
    divided by ``rho A l^3 Omega0^2`` (module docstring): (mass with rotary inertia ``Xd``,
    gyroscopic per unit spin ``Xp (du' v' - dv' u')``, bending ``X2 (du'' u'' + dv'' v'')``
    (also the Kelvin-Voigt damping's pattern), the span torque's ``dv'' u' - du'' v''`` per
    unit G1, and the Kelvin-Voigt circulatory pattern ``X2 (du'' v'' - dv'' u'')``).
    One assembly for the single shaft and a driveline's intermediate shafts."""
    h = 1.0 / ne
    nn = 4 * (ne + 1)
    E00, E11, E22, E21 = element_matrices(h)
    e = np.arange(ne)
    iu = np.stack([4 * e, 4 * e + 1, 4 * e + 4, 4 * e + 5], axis=1)  # (ne, 4)
    iv = iu + 2

    def block(rows, cols, A):
        out = np.zeros((nn, nn))
        np.add.at(out, (rows[:, :, None], cols[:, None, :]), np.broadcast_to(A, (ne, 4, 4)))
        return out

    Suu, Svv = block(iu, iu, E22), block(iv, iv, E22)
    Ruu, Rvv = block(iu, iu, E11), block(iv, iv, E11)
    M = block(iu, iu, E00) + block(iv, iv, E00) + Xd * (Ruu + Rvv)
    G = Xp * (block(iu, iv, E11) - block(iv, iu, E11))
    Kt = block(iv, iu, E21) - block(iu, iv, E21)
    return M, G, X2 * (Suu + Svv), Kt, X2 * (block(iu, iv, E22) - block(iv, iu, E22))


def _check_choice(value, name, choices):
    if value not in choices:
        raise InputError(f"{name} must be one of {choices}, got {value!r}")


class FiniteElementShaft(LinearModel):
    """Linear FE model of the driven shaft (see module docstring)."""

    name = FE

    def __init__(self, case: Case, elements: int = 16, modes: int | str | None = "converged",
                 beam_theory: str = "rayleigh", root: str = "hooke",
                 root_torque: str = "semitangential", end: str = "bearing",
                 speed_ratio: str = "exact"):
        if isinstance(elements, bool) or not isinstance(elements, (int, np.integer)) or elements < 1:
            raise InputError(f"elements must be an integer >= 1, got {elements!r}")
        LINEAR_IMPLEMENTS.check(self.name, case)
        load = case.load
        _check_choice(beam_theory, "beam_theory", BEAM_THEORIES)
        _check_choice(root, "root", ROOTS)
        _check_choice(root_torque, "root_torque", ROOT_TORQUES)
        _check_choice(end, "end", ENDS)
        _check_choice(speed_ratio, "speed_ratio", SPEED_RATIO_FORMS)
        self.case = case
        self.elements = int(elements)
        self.beam_theory = beam_theory
        self.load = load
        self.root = root
        self.root_torque = root_torque
        self.end = end
        self.speed_ratio = speed_ratio
        self._assemble()
        n_nodal = len(self._keep)
        self.mode_choice = modes if isinstance(modes, str) else "given"
        if modes == "all":
            modes = None
        elif modes == "converged":
            modes = self.converged_modes()
        elif modes is not None:
            if isinstance(modes, bool) or not isinstance(modes, (int, np.integer)) \
                    or not 1 <= modes <= n_nodal:
                raise InputError(f"modes must be 'converged', 'all' or an integer in [1, "
                                 f"{n_nodal}] (the free nodal dofs of {self.elements} "
                                 f"elements), got {modes!r}")
            modes = int(modes)
        else:
            self.mode_choice = "all"
        self.modes = modes
        self._rest = None  # (shapes, nu_n) of the retained coordinates, on demand
        # the root spin coupling acts at a Hooke joint only
        self.spin = RootSpin(case if root == "hooke" else case.with_idealization(
            load_law="driving-torque"))
        if modes is None:
            self._basis = None
            self.n_base = n_nodal
            names = tuple(self._nodal_names[i] for i in self._keep)
        else:
            self._rest = self._at_rest(modes)
            self._basis = self._rest[0]
            self.n_base = modes
            names = tuple(f"mode{k + 1}" for k in range(modes))
        self.n_dof = self.n_base + self.spin.extra
        self.dof_names = names + self.spin.dof_names()
        self._reduced = {k: self._project(v) for k, v in self._nodal.items()}
        root_slopes = np.zeros((2, self._n_all))
        root_slopes[0, 1], root_slopes[1, 3] = 1.0, 1.0
        self._root_slopes = self._project_rows(root_slopes[:, self._keep])

    # ---- assembly ------------------------------------------------------------------
    def _assemble(self):
        c = self.case
        ne = self.elements
        h = 1.0 / ne
        nn = 4 * (ne + 1)
        rhoA, EI, l, W0 = c.mass_per_length, c.bending_stiffness, c.length, c.omega0
        ref = rhoA * l**3 * W0**2  # the weak form is divided by this
        X2 = EI / l / ref
        Ip = c.polar_inertia_per_length
        rayleigh = self.beam_theory == "rayleigh"
        Xd = 0.5 * Ip / (rhoA * l**2) if rayleigh else 0.0  # I_d / (rho A l^2)
        Xp = Ip / (rhoA * l**2) if rayleigh else 0.0  # I_p / (rho A l^2)
        mu = c.kelvin_voigt_time

        M, G, S, Kt, A = span_matrices(ne, X2, Xd, Xp)
        Kb = S.copy()  # the bearing springs are added to it below
        KV_C = mu * W0 * S  # per unit nu
        KV_K = mu * W0 * A  # per unit nu p2

        uL, upL, vL, vpL = 4 * ne, 4 * ne + 1, 4 * ne + 2, 4 * ne + 3
        up0, vp0 = 1, 3
        C = np.zeros((nn, nn))
        if self.end == "bearing":
            Kb[uL, uL] += c.kx / (rhoA * l * W0**2)
            Kb[vL, vL] += c.ky / (rhoA * l * W0**2)
            C[uL, uL] += c.cx / (rhoA * l * W0)
            C[vL, vL] += c.cy / (rhoA * l * W0)
        # load at z = l: + T f (du' v' - dv' u')
        fl = LOAD_TANGENT_SHARE[self.load]
        Kt[upL, vpL] += fl
        Kt[vpL, upL] -= fl
        # driving moment at z = 0: - T f (du' v' - dv' u'); the Hooke joint's axial part
        # tilted with the end section is a follower root torque (f = 1)
        f0 = {"hooke": 1.0, "pinned": LOAD_TANGENT_SHARE[self.root_torque], "clamped": 0.0}[self.root]
        Kt[up0, vp0] -= f0
        Kt[vp0, up0] += f0
        K0j, Ksj, Kcj = (np.zeros((nn, nn)) for _ in range(3))
        F0, Fs, Fc = (np.zeros(nn) for _ in range(3))
        if self.root == "hooke":  # -du0' My2 + dv0' Mx2, per unit G1 (eqs 26-27)
            a0, d0 = c.alpha0, c.delta0
            K0j[up0, vp0], K0j[vp0, up0] = 0.5, -0.5
            Ksj[up0, up0], Ksj[vp0, vp0] = 0.5, -0.5
            Kcj[up0, vp0], Kcj[vp0, up0] = -0.5, -0.5
            F0[[up0, vp0]] = 0.5 * d0, 0.5 * a0
            Fs[[up0, vp0]] = -0.5 * a0, -0.5 * d0
            Fc[[up0, vp0]] = -0.5 * d0, 0.5 * a0

        fixed = []
        if self.root in ("hooke", "pinned"):
            fixed += [0, 2]
        elif self.root == "clamped":
            fixed += [0, 1, 2, 3]
        if self.end == "pinned":
            fixed += [uL, vL]
        self._keep = np.setdiff1d(np.arange(nn), fixed)
        self._n_all = nn
        self._h = h
        k = np.ix_(self._keep, self._keep)
        self._nodal = {
            "M": M[k], "C": (C + KV_C)[k], "G": G[k], "Kb": Kb[k], "Kr": KV_K[k],
            "Kt": Kt[k], "K0j": K0j[k], "Ksj": Ksj[k], "Kcj": Kcj[k],
            "F0": F0[self._keep], "Fs": Fs[self._keep], "Fc": Fc[self._keep],
        }
        Z = np.repeat(np.arange(ne + 1) * h, 4)
        kinds = ("u/l", "u'", "v/l", "v'") * (ne + 1)
        self._nodal_names = tuple(f"{kd}@{z:g}" for kd, z in zip(kinds, Z))

    def refined(self) -> "FiniteElementShaft":
        """The same shaft with twice the elements and the same choice of modes (to see which
        results are converged)."""
        modes = self.modes if self.mode_choice == "given" else self.mode_choice
        return FiniteElementShaft(self.case, elements=2 * self.elements, modes=modes,
                                  beam_theory=self.beam_theory, root=self.root,
                                  root_torque=self.root_torque, end=self.end,
                                  speed_ratio=self.speed_ratio)

    def converged_modes(self) -> int:
        """How many of the lowest at-rest modes are converged: their frequency changes by
        less than :data:`CONVERGED` when the mesh is doubled (all of them contiguous from the
        lowest). InputError when fewer than two are (too coarse a mesh)."""
        twin = FiniteElementShaft(self.case, 2 * self.elements, "all", self.beam_theory,
                                  self.root, self.root_torque, self.end, self.speed_ratio)
        n = len(self._keep)
        mine = self._at_rest(n)[1]
        fine = twin._at_rest(n)[1]
        ok = np.abs(mine - fine) <= CONVERGED * np.maximum(fine, 1e-300)
        count = int(np.argmin(ok)) if not ok.all() else n
        count -= count % 2  # whole pairs: the x- and y-plane modes of an order together
        if count < 2:
            raise InputError(f"elements = {self.elements}: fewer than two at-rest modes are "
                             f"converged (frequency change under {100 * CONVERGED:g} % when the "
                             "mesh is doubled); use more elements, or modes='all' / an integer")
        return count

    def _at_rest(self, m):
        """Lowest m modes of K(Gamma=0, nu=0) x = nu_n^2 M x in nodal coordinates."""
        lam, X = eigh(self._nodal["Kb"], self._nodal["M"])  # full solve: faster than a subset
        return X[:, :m], np.sqrt(np.maximum(lam[:m], 0.0))

    def _project(self, A):
        P = self._basis
        if P is None:
            return A
        return P.T @ A if A.ndim == 1 else P.T @ A @ P

    def _project_rows(self, R):
        """Rows of nodal functionals (like the root slopes) on the retained coordinates."""
        return R if self._basis is None else R @ self._basis

    # ---- the interface ----------------------------------------------------------------
    def coefficients(self, nu, gamma):
        c, R = self.case, self._reduced
        g1 = c.torque(float(gamma)) / (c.mass_per_length * c.omega0**2 * c.length**3)
        pc = PeriodicCoefficients(
            M=nu**2 * R["M"],
            C0=nu * R["C"],
            Cp=nu**2 * R["G"],
            K0=R["Kb"] + g1 * R["K0j"],
            Kp=g1 * R["Kt"],
            Ks=g1 * R["Ksj"],
            Kc=g1 * R["Kcj"],
            f0=g1 * R["F0"],
            fs=g1 * R["Fs"],
            fc=g1 * R["Fc"],
            alpha0=c.alpha0,
            delta0=c.delta0,
            speed_ratio=self.speed_ratio,
            Kr=nu * R["Kr"],
        )
        return self.spin.augment(pc, nu, self._root_slopes, c.mass_per_length * c.length**3)

    def modes_at_rest(self):
        """(nu_n, basis) of the retained lateral coordinates (without the root spin's
        torsional ones): nu_n (units of Omega0) of the at-rest modes of the shaft alone and
        their shapes in the model's own coordinates (columns). With ``modes=m`` the
        coordinates are these modes (basis = identity, m x m); with ``modes=None`` all
        nodal mode shapes (mass-normalized)."""
        if self._rest is None:
            self._rest = self._at_rest(self.n_base)
        shapes, nu_n = self._rest
        if self._basis is not None:
            return nu_n.copy(), np.eye(self.n_base)
        return nu_n.copy(), shapes.copy()

    def modal_basis(self, m):
        """(shapes, nu_n): the lowest m at-rest mode shapes in nodal coordinates (free dofs,
        as :attr:`dof_names` of the nodal model; mass-normalized) and their nu_n."""
        n_nodal = len(self._keep)
        if isinstance(m, bool) or not isinstance(m, (int, np.integer)) or not 1 <= m <= n_nodal:
            raise InputError(f"m must be an integer in [1, {n_nodal}], got {m!r}")
        X, nu_n = self._at_rest(int(m))
        return X, nu_n

    def _nodal_full(self, q):
        """All 4 (elements + 1) nodal values (eliminated dofs 0) from q of shape (n, ...)."""
        q = np.asarray(q)
        if self._basis is not None:
            q = np.tensordot(self._basis, q, axes=(1, 0))
        full = np.zeros((self._n_all,) + q.shape[1:], dtype=q.dtype)
        full[self._keep] = q
        return full

    def _interpolation(self, stations, derivative=0):
        """(2, P, n_all) matrices taking the full nodal vector to (U, V) (or a Z
        derivative) at the stations."""
        Z = np.asarray(stations, dtype=float).ravel()
        if np.any(~np.isfinite(Z)) or np.any((Z < 0) | (Z > 1)):
            raise InputError(f"stations must lie in [0, 1] (Z = z / l), got {list(Z)}")
        ne, h = self.elements, self._h
        e = np.minimum((Z / h).astype(int), ne - 1)
        xi = Z / h - e
        Nd = hermite(xi, h)[derivative]  # (4, P)
        out = np.zeros((2, len(Z), self._n_all))
        p = np.arange(len(Z))
        for plane in (0, 1):
            for a, off in enumerate((0, 1, 4, 5)):
                out[plane, p, 4 * e + off + 2 * plane] = Nd[a]
        return out

    def end_map(self):
        full = np.zeros((self._n_all, self.n_dof))
        full[self._keep, :self.n_base] = (np.eye(len(self._keep)) if self._basis is None
                                          else self._basis)
        ne = self.elements
        return full[[4 * ne, 4 * ne + 2]]

    def observe(self, x, stations=(0.5, 1.0)):
        x = np.asarray(x)
        q = x[: self.n_base]
        full = self._nodal_full(q)
        ne, l = self.elements, self.case.length
        out = {"gamma": -full[4 * ne + 2], "beta": full[4 * ne]}
        Z = np.asarray(stations, dtype=float).ravel()
        H = self._interpolation(Z)
        U = np.tensordot(H[0], full, axes=(1, 0))
        V = np.tensordot(H[1], full, axes=(1, 0))
        for j, z in enumerate(Z):
            out[f"U@{z:g}"] = l * U[j]
            out[f"V@{z:g}"] = l * V[j]
        return out
