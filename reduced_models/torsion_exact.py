"""Torsion of a driveline with the joints' exact functions: the lumped chain of
:func:`ujoint.driveline_torsion.lumped_torsion` (the machine of :mod:`.torsion` and of
:mod:`multibody.driveline`), non-linear, and its multipliers about its periodic steady motion.

Why beside the linear model: :mod:`.torsion` is first order in each joint's harmonic R. A
shaft spring k after a joint enters the linear model as ``k g'^2`` with ``g'^2 = 1 + 2 Re(R
e^2i tau)``, and the ``O(k R^2)`` it drops is measured against the stiffness of the mode in
question. For a mode that lives in a soft element (a coupling of stiffness k_c) while the
shafts are stiff, ``k R^2 / k_c`` can exceed the zone's own width (of order R), and the
linear model misplaces that zone. This model keeps every harmonic and linearizes about the
motion the chain actually runs in (found by shooting), so it decides such cases.

Each joint j is the Hooke joint's closed form in its input angle ``theta``:
``g_j(theta) = theta + c_j + atan2(sin u, cos b_j cos u) - u``, ``u = theta - phi_j``, with
``phi_j`` the input angle at which the chain's exact speed ratio across the joint is largest
(1 / cos b_j) and ``c_j`` the offset that puts the rigid chain where
:class:`ujoint.driveline.Chain` puts it (both taken from the chain once; checked in the
tests against the chain's angles at every tau). The state is each node's angle and speed
(d/dtau) from the rigid chain's motion with the static twist ``-T0 x compliance``, in the
reduced models' time ``tau = Omega t``.
"""

from __future__ import annotations

import math

import numpy as np

from ujoint.models import TORSION_EXACT

# above 1 this counts as unstable: the shooting Jacobian's error (central differences,
# measured 1e-10 outside the zones of an undamped chain)
UNSTABLE_TOLERANCE = 1e-7
SHOOTING_OPTIONS = ("h", "rtol", "tol", "max_newton", "continuation")  # orbit_multipliers'
HARMONICS = 16  # of 2 tau in each shaft's nominal speed (the series falls as tan^2(b / 2)^m)
_SAMPLES = 256


def _series(tau, f, m):
    """Cosine and sine coefficients of the harmonics 2, 4, .., 2m of samples ``f(tau)``."""
    k = 2 * np.arange(1, m + 1)
    c = 2.0 * np.mean(f[None, :] * np.cos(np.outer(k, tau)), axis=1)
    s = 2.0 * np.mean(f[None, :] * np.sin(np.outer(k, tau)), axis=1)
    return k, c, s


class TorsionExact:
    """The lumped chain with exact joints (module docstring); ``rhs(nu, gamma)`` for the
    shooting of :func:`.orbit.orbit_multipliers`."""

    name = TORSION_EXACT

    def __init__(self, case, segments: int = 1):
        from scipy.optimize import brentq

        from ujoint.driveline_torsion import model_chain

        chain = model_chain(self.name, case, segments)
        self.case, self.segments, self.lumped = case, int(segments), chain
        self.n_dof = len(chain.nodes)
        self.dof_names = tuple(n[0] for n in chain.nodes)
        ch = case.chain()
        tau = np.linspace(0.0, math.pi, _SAMPLES, endpoint=False)
        kin = ch.kinematics(tau)
        self._angle0 = kin.angle[:, 0] - tau[0]  # each shaft's angle at tau = 0
        # each shaft's speed as a series in 2 tau (its mean is exactly 1)
        self._speed = [_series(tau, w - 1.0, HARMONICS) for w in kin.speed]
        self._joints = []
        F = ch.frames()
        for j, joint in enumerate(case.joints, start=1):
            # phi_j: the input angle at which joint j's incoming arm lies in its bend plane
            # (the ratio's largest value, 1 / cos b), a simple root of arm . normal
            normal = np.cross(F[j - 1][:, 2], F[j][:, 2])
            if np.linalg.norm(normal) < 1e-14:  # a straight joint: g = theta + c
                self._joints.append((1.0, 0.0, float(kin.angle[j, 0] - kin.angle[j - 1, 0])))
                continue

            def side(t, j=j, normal=normal):
                return float(ch.kinematics(np.array([t])).arms[j - 1][0][:, 0] @ normal)

            dots = np.array([a @ normal for a in kin.arms[j - 1][0].T])
            i = int(np.flatnonzero(np.sign(dots[:-1]) != np.sign(dots[1:]))[0])
            t_star = brentq(side, tau[i], tau[i + 1], xtol=1e-15)
            a = ch.kinematics(np.array([t_star])).angle[:, 0]
            self._joints.append((math.cos(joint.angle), float(a[j - 1]),
                                 float(a[j] - a[j - 1])))
            # the offset on the chain's own branch of the angles (a single point's angle is
            # not unwrapped with the turn's)
            miss = kin.angle[j, 0] - self.joint(j, kin.angle[j - 1, 0])[0]
            cb, phi, c = self._joints[-1]
            self._joints[-1] = (cb, phi, c + 2.0 * math.pi * round(miss / (2.0 * math.pi)))
        t = np.linspace(0.0, math.pi, _SAMPLES, endpoint=False)
        self._load_mean = float(np.mean(self.nominal(len(case.shafts), t)[0] - t))

    # ---- the chain's functions --------------------------------------------------------------
    def joint(self, j, theta):
        """(g, g', g'') of joint j (1-based) at input angles ``theta``."""
        cb, phi, c = self._joints[j - 1]
        u = theta - phi
        su, cu = np.sin(u), np.cos(u)
        s2 = 1.0 - cb * cb
        den = 1.0 - s2 * cu * cu
        g = theta + c + np.arctan2(su * (1.0 - cb) * cu, cb * cu * cu + su * su)
        return g, cb / den, -cb * s2 * np.sin(2.0 * u) / den ** 2

    def nominal(self, s, tau):
        """(angle, d/dtau, d2/dtau2) of shaft s of the rigid chain at driver angles tau."""
        k, c, sn = self._speed[s]
        tau = np.asarray(tau, dtype=float)
        ph = np.multiply.outer(tau, k)
        ang = self._angle0[s] + tau + (np.sin(ph) @ (c / k) - (np.cos(ph) - 1.0) @ (sn / k))
        w = 1.0 + np.cos(ph) @ c + np.sin(ph) @ sn
        dw = -np.sin(ph) @ (c * k) + np.cos(ph) @ (sn * k)
        return ang, w, dw

    def rhs(self, nu, gamma):
        """f(tau, x) with x' = f(tau, x), x = (y, y') the nodes' deviations (rad, per tau);
        x may hold columns (2n, m)."""
        d, ch = self.case, self.lumped
        n = self.n_dof
        Om = float(nu) * d.omega0
        T0 = d.torque(gamma)
        o, o_load = ch.static_twist(T0)
        J = ch.inertia * Om * Om
        shafts = ch.shaft_of
        distinct = sorted(set(int(x) for x in shafts))
        load_mean = self._load_mean  # the load turns at exactly the driving speed
        cd = ch.coupling_damping * Om
        cl = d.load.damping * Om

        def f(tau, x):
            x = np.asarray(x, dtype=float)
            y, v = x[:n], x[n:]
            ang = np.empty_like(y)
            spd = np.empty_like(y)
            acc0 = np.empty(n)
            nominal = {s: self.nominal(s, tau) for s in distinct}  # once per shaft
            for i in range(n):
                a, w, dw = nominal[shafts[i]]
                ang[i] = a + o[i] + y[i]
                spd[i] = w + v[i]
                acc0[i] = dw
            torque = np.zeros_like(y)
            if ch.source_node is not None:  # a torque-driven source: the mean torque
                torque[ch.source_node] += T0
            for i_spring, (p, q, k, j, _) in enumerate(ch.springs):
                xp = tau if p is None else ang[p]
                if j is not None:
                    gp, dg, _ = self.joint(j, xp)
                else:
                    gp, dg = xp, 1.0
                xq = tau + load_mean + o_load if q is None else ang[q]
                phi = xq - gp
                t_q = -k * phi
                if i_spring == 0 and cd:  # the coupling's damper on the twist rate
                    t_q = t_q - cd * (spd[q] - (1.0 if p is None else spd[p]))
                if q is not None:
                    torque[q] += t_q
                if p is not None:
                    torque[p] -= t_q * dg
            if ch.load_node is not None:
                torque[ch.load_node] += -T0 - cl * (spd[ch.load_node] - 1.0)
            acc = torque / J[:, None] if y.ndim == 2 else torque / J
            acc = acc - (acc0[:, None] if y.ndim == 2 else acc0)
            return np.concatenate([v, acc])

        return f

    def observe(self, x, stations=()):
        x = np.asarray(x)
        return {name: x[i] for i, name in enumerate(self.dof_names)}


def multipliers(model: TorsionExact, nu: float, gamma: float, **options):
    """Multipliers about the periodic steady motion (:func:`.orbit.orbit_multipliers`),
    each named by the at-rest mode of the linear model of the same machine."""
    from ujoint import options as options_

    from .orbit import orbit_multipliers
    from .torsion import TorsionLinear

    options_.check("driveline-torsion-exact multipliers", options, SHOOTING_OPTIONS)
    # no torque continuation by default: the chain's steady motion is a small forced one,
    # which Newton finds from the rigid chain's in a few steps
    # and central differences of 1e-5 rad (shooting's 1e-6 leaves up to 2e-7 of integration
    # noise on the moduli of the pairs off a zone of the Z and W propeller shafts, which an
    # undamped chain has on the unit circle; 1e-5 leaves below 1e-8)
    options = {"continuation": 1, "h": 1e-5, **options}
    return orbit_multipliers(model, nu, gamma, linear=TorsionLinear(model.case, model.segments),
                             **options)


def zones(model: TorsionExact, gamma: float, nu_lo: float, nu_hi: float, n_scan: int = 21,
          xtol: float = 1e-7, **options):
    """Unstable intervals in [nu_lo, nu_hi] at ``gamma`` (:func:`ujoint.zone_scan.unstable_intervals`
    on the spectral radius about the steady motion), each named by the dominant at-rest mode
    at its centre."""
    from ujoint import options as options_
    from ujoint.zone_scan import scan_zones

    options_.check("zones", options, SHOOTING_OPTIONS)
    return scan_zones(model, gamma, nu_lo, nu_hi, n_scan, xtol,
                      lambda nu: multipliers(model, nu, gamma, **options),
                      lambda c: f"mode nu_n = {c.mode_nu_n[0]:.4g}", UNSTABLE_TOLERANCE)
