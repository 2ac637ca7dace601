"""Torsion of a driveline: lumped inertias and shaft springs coupled through Hooke joints.

The machine (:class:`ujoint.driveline_case.Driveline`): a source turning at the driving
speed Omega (or a torque-driven source inertia, its mean speed held by a constant-speed
load: a free node whose constant torque balances the chain's mean torque, so it enters
the deviations only through its inertia), an optional elastic coupling (``[driver]``) to the first joint's input yoke,
the chain's shafts as torsional springs ``G J / l`` (``segments`` elements each), the joints,
and the load on the last shaft's far end (``[load]``: a constant-speed dynamometer, or an
inertia with viscous damping about the mean speed). The mean torque ``T0`` runs through
every shaft (the joints pass mean power without loss and every shaft's mean speed is the
driver's), so the torque group is the single-joint case's ``Gamma = T0 / (2 J Omega0^2)``
with the reference shaft's J and Omega0 (:attr:`Driveline.reference_shaft`).

Lumping. Each element's polar inertia is split half to each of its nodes, except that the
node right after a joint (the joint's output yoke) is massless and its share goes to the
next node: the output yoke's angle is then the joint's function ``g_j`` of its input
angle, not a coordinate, and the mass matrix is constant. With one element per shaft a
shaft's whole inertia sits at its far end; the lumping converges as ``segments`` grows.

Linearization. About the rigid chain's motion with every shaft's static twist ``T0 / k``,
to first order in each joint's 2 Omega speed-ratio harmonic (the ratio ``g_j' = 1 +
Re(R_j e^2i tau)``, ``|R_j| = 2 tan^2(beta_j / 2)`` for one joint; :func:`joint_harmonics`
takes ``R_j`` from the exact kinematics of :class:`ujoint.driveline.Chain`, so planes and
phases enter exactly) and to first order in the twist. A joint spring of stiffness k
between the input node p and the output shaft's first node q stores ``k (x_q - g(x_p))^2
/ 2``, hence the stiffness ``k g'^2 + T0 g''`` at p and ``-k g'`` between p and q: the 2
tau modulation that makes the zones, and the torque's part of it. A shaft's twist turns
the next joint's input by ``-T0 / k`` and so the phase of its harmonic (``R (1 + 2 i o)``):
torque wind-up shifts a Z arrangement's cancellation. Dropped: O(beta^4) (the 4 tau
harmonics of g'), the products of twist and beta^2 with T0 (second order in torque).

Result: the one periodic form of :mod:`.system` (``M q'' + C0 q' + (K0 + sin 2tau Ks + cos
2tau Kc) q = f``; Kp, Cp, Kr zero), in the reduced models' units (inertia J, time Omega0 t),
so Floquet, zones, charts and Hill's method run on it unchanged.
"""

from __future__ import annotations

import math

import numpy as np

from ujoint.models import TORSION

from .system import LinearModel, PeriodicCoefficients

HARMONIC_SAMPLES = 64  # samples of one driver turn for the joints' 2 tau harmonics


def joint_harmonics(chain) -> np.ndarray:
    """Complex ``R_j`` of every joint: the 2 tau harmonic of its speed ratio
    ``omega_j / omega_(j-1)`` along the chain's motion at constant driving speed,
    ``omega_j / omega_(j-1) = 1 + Re(R_j e^(2 i tau)) + O(beta^4)``."""
    tau = np.linspace(0.0, 2.0 * math.pi, HARMONIC_SAMPLES, endpoint=False)
    w = chain.kinematics(tau).speed
    ratio = w[1:] / w[:-1]
    return 2.0 * np.mean(ratio * np.exp(-2j * tau), axis=1)


def _re(A):
    """(cos, sin) coefficients of ``Re(A e^(2 i tau))``."""
    return np.real(A), -np.imag(A)


class TorsionLinear(LinearModel):
    """The driveline's torsion, linear and 2 tau periodic (module docstring).

    Coordinates: the angles of the free nodes from their nominal motion (rad), ``dof_names``
    ``source`` (a torque-driven source), ``driver`` (the input yoke on an elastic coupling) and ``<shaft>.<k>`` (the k-th node of
    a shaft, the last one its far end, the load on the last shaft's)."""

    name = TORSION
    n_base = 0  # no lateral coordinates: every mode is torsional

    def __init__(self, case, segments: int = 1):
        from ujoint.driveline_torsion import model_chain

        chain = model_chain(self.name, case, segments)
        self.case = case
        self.segments = int(segments)
        self.speed_ratio = "exact"
        self.harmonics = joint_harmonics(case.chain())
        self.dof_names = tuple(n[0] for n in chain.nodes)
        self.n_dof = len(chain.nodes)
        self._inertia = chain.inertia
        self._shaft_of = chain.shaft_of
        self._springs = chain.springs
        self._load_node = chain.load_node
        self._coupling_damping = chain.coupling_damping

    # ---- the periodic form ----------------------------------------------------------------
    def coefficients(self, nu, gamma):
        d = self.case
        n, R = self.n_dof, self.harmonics
        Jr, w0 = d.J, d.omega0
        kunit = Jr * w0 ** 2
        T0 = d.torque(gamma)
        M = nu ** 2 * np.diag(self._inertia) / Jr
        C = np.zeros((n, n))
        K0, Kc, Ks = (np.zeros((n, n)) for _ in range(3))
        fc, fs = np.zeros(n), np.zeros(n)
        # each joint's harmonic with the phase its input's static twist gives it
        Rtw = np.array(R, dtype=complex)
        for p, q, k, j, comp in self._springs:
            if j is not None:
                Rtw[j - 1] = R[j - 1] * (1.0 - 2j * T0 * comp)
        # the nominal speed of shaft s: 1 + Re(S_s e^2i tau), S_s = sum of its joints'
        S = np.concatenate([[0.0], np.cumsum(Rtw)])

        def add(A, i, jj, val):
            if i is not None and jj is not None:
                A[i, jj] += val

        for p, q, k, j, comp in self._springs:
            kk = k / kunit
            if j is None:  # a spring within one shaft (or the coupling to the source)
                for a, b, v in ((p, p, kk), (q, q, kk), (p, q, -kk), (q, p, -kk)):
                    add(K0, a, b, v)
            else:
                Rj, Rg = Rtw[j - 1], R[j - 1]
                add(K0, q, q, kk)
                for a, b in ((p, q), (q, p)):
                    add(K0, a, b, -kk)
                    c_, s_ = _re(-kk * Rj)
                    add(Kc, a, b, c_)
                    add(Ks, a, b, s_)
                if p is not None:
                    K0[p, p] += kk
                    c_, s_ = _re(2.0 * kk * Rj + 2.0 * T0 / kunit * 2j * Rg)
                    Kc[p, p] += c_
                    Ks[p, p] += s_
                    c_, s_ = _re(-T0 / kunit * Rj)  # the torque through the joint, T0 g'
                    fc[p] += c_
                    fs[p] += s_
            if q is None and p is not None:  # the spring into the constant-speed load:
                # the chain's oscillation xi_N = Re(S_N e^2i tau / 2i) against it
                c_, s_ = _re(-kk * S[-1] / 2j)
                fc[p] += c_
                fs[p] += s_
        if self._coupling_damping:  # across springs[0] (from the source)
            p, q = self._springs[0][:2]
            c = nu * self._coupling_damping / (Jr * w0)
            for a, b, v in ((p, p, c), (q, q, c), (p, q, -c), (q, p, -c)):
                add(C, a, b, v)
        if self._load_node is not None:
            ln = self._load_node
            C[ln, ln] += nu * d.load.damping / (Jr * w0)
            c_, s_ = _re(-nu * d.load.damping / (Jr * w0) * S[-1])
            fc[ln] += c_
            fs[ln] += s_
        # the nominal motion's own acceleration: -J Omega^2 d(speed)/dtau
        for i in range(n):
            c_, s_ = _re(-M[i, i] * 2j * S[self._shaft_of[i]])
            fc[i] += c_
            fs[i] += s_
        zero = np.zeros((n, n))
        return PeriodicCoefficients(M=M, C0=C, Cp=zero, K0=K0, Kp=zero, Ks=Ks, Kc=Kc,
                                    f0=np.zeros(n), fs=fs, fc=fc, alpha0=0.0, delta0=0.0)

    def end_map(self):
        """No lateral motion: the bearing-end displacement is zero."""
        return np.zeros((2, self.n_dof))

    def observe(self, x, stations=()):
        x = np.asarray(x)
        return {name: x[i] for i, name in enumerate(self.dof_names)}

    def describe(self) -> dict:
        return {"dofs": list(self.dof_names), "inertia_kg_m2": self._inertia.tolist(),
                "segments": self.segments,
                "harmonics": [[float(abs(r)), float(np.degrees(np.angle(r)))]
                              for r in self.harmonics]}


# a mode's zone counts as placed by the linear model when the stiffness it drops shifts the
# mode by at most this share of the zone's width
PLACEMENT_SHARE = 0.1


def mode_validity(model: TorsionLinear, gamma: float = 0.0) -> list[dict]:
    """Per at-rest mode r (shapes phi_r): the width of its principal zone to first order,
    relative in nu, ``w_r = |phi^T (Kc - i Ks) phi| / (2 phi^T K0 phi)`` (Mathieu's q), and
    the relative shift in nu of the mode by what the linear model drops,
    ``s_r = sum_j k_j |R_j|^2 phi_p^2 / 2 / (2 phi^T K0 phi)`` (the mean of ``g'^2 - 1`` at
    each joint's input node p: the O(k R^2) term, largest where a mode lives in a soft
    element between stiff shafts, where the linear model's own second-order effects move the
    zone by about as much and the exact chain's cancel). ``placed``: s_r <= PLACEMENT_SHARE
    w_r. Measured on the rig at 10 deg: s = 5.1e-3 for the coupling mode, whose linear zone
    sits 5.2e-3 below its nu_n while the exact and Exudyn chains' contain nu_n."""
    from .frequencies import modes_at_rest

    pc = model.coefficients(1.0, gamma)
    nu_n, V = modes_at_rest(model)
    unit = model.case.J * model.case.omega0 ** 2
    out = []
    for r in range(V.shape[1]):
        phi = V[:, r]
        k0 = float(phi @ pc.K0 @ phi)
        w = abs(complex(phi @ pc.Kc @ phi, -(phi @ pc.Ks @ phi))) / (2.0 * k0)
        dropped = sum(k / unit * abs(model.harmonics[j - 1]) ** 2 / 2.0 * phi[p] ** 2
                      for p, q, k, j, _ in model._springs if j is not None and p is not None)
        s = dropped / (2.0 * k0)
        out.append({"mode": r, "nu_n": float(nu_n[r]), "width": float(w),
                    "dropped_shift": float(s), "placed": bool(s <= PLACEMENT_SHARE * w)})
    return out


def validity(model: TorsionLinear, pairs=None) -> tuple[dict, str]:
    """(dict, line) for the registry: which modes' principal zones the linear model places
    (:func:`mode_validity`); the others need ``driveline-torsion-exact`` or the multibody
    chain."""
    rows = mode_validity(model)
    bad = [r for r in rows if not r["placed"]]
    d = {"model": model.name, "valid": not bad, "modes": rows, "share": PLACEMENT_SHARE}
    if not bad:
        return d, (f"valid: every mode's zone is placed (the dropped O(k R^2) shifts each by "
                   f"at most {PLACEMENT_SHARE:g} of its zone's width)")
    names = ", ".join(f"nu_n = {r['nu_n']:.4g} (shift {r['dropped_shift']:.1e} against "
                      f"width {r['width']:.1e})" for r in bad)
    return d, (f"the zones of the modes at {names} are not placed by the linear model (its "
               "dropped O(k R^2) exceeds a tenth of their width): use driveline-torsion-exact "
               "or exudyn-driveline-torsion there")
