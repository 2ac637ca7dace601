"""The damping that the time integrator adds, per mode, and the settings that bound it.

Exudyn integrates with generalized-alpha (Lie-group form for the rotations) of spectral
radius ``rho_inf`` at infinite frequency. For a linear mode of angular frequency ``omega``
and step ``h`` its amplification matrix is that of Chung and Hulbert's scheme (J. Appl. Mech.
60, 1993): ``alpha_m = (2 rho - 1) / (rho + 1)``, ``alpha_f = rho / (rho + 1)``,
``gamma = 1/2 - alpha_m + alpha_f``, ``beta = (1 - alpha_m + alpha_f)^2 / 4``. Its principal
eigenvalue's modulus below 1 is the numerical decay per step (:func:`decay_per_step`): about
``(omega h)^4`` times a factor that grows as ``rho_inf`` falls. Measured against the beam
(docs/multibody.md): at rho_inf = 0.8 and 32 steps per period the laboratory's pair near
nu_n = 18.4 decays by 0.0074 per revolution at nu = 0.08 (this formula: 0.00742), as much as
its physical bearing damping; at 0.98, 6e-6.

A growth that a comparison judges must not be decided by the integrator: :func:`bounded`
chooses ``rho_inf`` (and, if that is not enough, more steps) so that every mode's numerical
decay stays below :data:`SHARE` of its physical decay (bearing dampers and material damping
at rest), and :func:`estimate` reports both per mode.
"""

from __future__ import annotations

import math

import numpy as np

SHARE = 0.05  # largest numerical / physical decay allowed, per mode
RHO_CANDIDATES = (0.8, 0.9, 0.95, 0.98)  # spectral radius 1 diverged with index-3 joints
MAX_STEP_FACTOR = 16


def parameters(rho_inf: float):
    """(alpha_m, alpha_f, gamma, beta) of Chung and Hulbert's generalized-alpha."""
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    return am, af, 0.5 - am + af, 0.25 * (1.0 - am + af) ** 2


def decay_per_step(omega_h, rho_inf: float):
    """ln|lambda| of the principal (oscillatory) eigenvalue of one step of an undamped
    mode, ``omega_h = omega h`` (arrays allowed); <= 0."""
    am, af, g, b = parameters(rho_inf)
    out = []
    for wh in np.atleast_1d(np.asarray(omega_h, dtype=float)):
        w2 = wh * wh
        # (d, h v, h^2 a) at n+1 from n: the balance at the alpha-points and Newmark's updates
        L = np.array([[(1.0 - af) * w2, 0.0, 1.0 - am], [1.0, 0.0, -b], [0.0, 1.0, -g]])
        R = np.array([[-af * w2, 0.0, -am], [1.0, 1.0, 0.5 - b], [0.0, 1.0, 1.0 - g]])
        lam = np.linalg.eigvals(np.linalg.solve(L, R))
        osc = lam[np.abs(lam.imag) > 1e-14 * np.abs(lam)]
        top = osc if len(osc) else lam
        out.append(math.log(float(np.max(np.abs(top)))))
    out = np.array(out)
    return out if np.ndim(omega_h) else float(out[0])


def numerical_decay_per_rev(omega, steps_per_rev: int, Omega: float, rho_inf: float):
    """Numerical decay per driving revolution of modes of angular frequency ``omega``
    (rad/s) at ``steps_per_rev`` steps per revolution of the driving speed Omega (rad/s)."""
    omega = np.asarray(omega, dtype=float)
    h = 2.0 * math.pi / Omega / steps_per_rev
    return -decay_per_step(omega * h, rho_inf) * steps_per_rev


def physical_decay_per_rev(basis, case, Omega: float) -> np.ndarray:
    """Physical decay per revolution of each at-rest mode of ``basis`` (a
    :class:`.floquet.Basis`): the bearing dampers on its end displacement,
    ``(cx u_l^2 + cy v_l^2) / (2 m)``, and material damping ``zeta_m omega^2 / Omega0``."""
    if basis.modes is not None:
        u, v, m = basis.modes.u[:, -1], basis.modes.v[:, -1], basis.modes.modal_mass
    else:
        u, v = basis.end_matrix[0], basis.end_matrix[1]
        m = basis.modal_mass
    sigma = (case.cx * u**2 + case.cy * v**2) / (2.0 * m)
    sigma = sigma + case.material_damping_ratio * basis.omega**2 / case.omega0
    return sigma * 2.0 * math.pi / Omega


def estimate(basis, case, Omega: float, steps_per_rev: int, rho_inf: float) -> dict:
    """Numerical and physical decay per revolution of every basis mode, and their largest
    ratio (what :func:`bounded` keeps below :data:`SHARE`)."""
    num = numerical_decay_per_rev(basis.omega, steps_per_rev, Omega, rho_inf)
    phys = physical_decay_per_rev(basis, case, Omega)
    ratio = np.where(phys > 0, num / np.maximum(phys, 1e-300), np.inf)
    return {"rho_inf": rho_inf, "steps_per_rev": int(steps_per_rev),
            "numerical_decay_per_rev": num.tolist(), "physical_decay_per_rev": phys.tolist(),
            "largest_share": float(np.max(ratio)) if len(ratio) else 0.0}


def bounded(basis, case, Omega: float, steps_per_rev: int, share: float = SHARE):
    """(rho_inf, steps_per_rev, estimate): the first of :data:`RHO_CANDIDATES` at the given
    steps whose numerical decay is below ``share`` of the physical decay of every basis
    mode; if none is, the steps are doubled (a multiple of 64, at most
    :data:`MAX_STEP_FACTOR` times) at the largest candidate. Modes without physical
    damping (an undamped case) are held to their numerical decay over the run being
    negligible instead: below ``share`` of 1e-4 per revolution."""
    phys = physical_decay_per_rev(basis, case, Omega)
    floor = np.maximum(phys, 1e-4)
    steps = int(steps_per_rev)
    for factor in range(0, int(math.log2(MAX_STEP_FACTOR)) + 1):
        n = steps * 2**factor
        cands = RHO_CANDIDATES if factor == 0 else RHO_CANDIDATES[-1:]
        for rho in cands:
            num = numerical_decay_per_rev(basis.omega, n, Omega, rho)
            if np.all(num <= share * floor):
                return rho, n, estimate(basis, case, Omega, n, rho)
    rho = RHO_CANDIDATES[-1]
    return rho, n, estimate(basis, case, Omega, n, rho)
