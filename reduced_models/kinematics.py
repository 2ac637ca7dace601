"""Hooke-joint kinematics: driven speed ratio p2, torque ratio p1, crosspiece normal e_n.

Geometry (paper section 2, Fig 2). The driving shaft spins about Z at angle tau = Omega t;
its crosspiece arm is ``a1 = (cos tau, sin tau, 0)`` in XYZ. The undeflected driven frame
xyz is XYZ rotated by alpha0 about Y, then delta0 about x_i (``R0 = Ry(alpha0) Rx(delta0)``).
The moving (non-spinning) shaft frame x2y2z2 is xyz rotated by beta about y, then gamma
about x1. The second arm is perpendicular to a1 and to the shaft axis k2, so the crosspiece
normal is ``e_n = (k2 - (a1.k2) a1) / eps`` with ``eps = sqrt(1 - (a1.k2)^2) = e_n.k2``;
with this phase convention eqs 14-16 are the first-order expansion of the exact e_n.

Exact results used here:

* driven angle ``psi = atan2(b, a)`` with ``(a, b, c) = R0^T a1`` (:func:`driven_angle`,
  public, checked against a yoke-arm vector construction in tests/test_kinematics.py),
  hence the speed ratio ``p2 = d psi / d tau = cos(alpha0) cos(delta0) / (a^2 + b^2)``;
* power through a massless joint: ``p1 = T / T0 = 1 / p2`` (also ``e_n.k / e_n.K``).

Erratum found here (docs/errata.md, "New erratum, eq 6"): eq 6 as printed has mean ``1 - (alpha0^2 + delta0^2)/2``,
but the driven shaft turns once per driving turn, so the exact ratio has mean exactly 1. Its
second-order expansion is ``1 + (alpha0^2 - delta0^2)/2 cos 2tau - alpha0 delta0 sin 2tau``:
eq 6 differs from it by the constant ``-(alpha0^2 + delta0^2)/2`` (and eq 28 by the opposite
constant). Both forms are offered; the models default to the exact ratio. In the models p2
only multiplies the tiny gyroscopic group (eta ~ 4e-5) and p1 the follower-torque terms, so
the choice does not move any result of the paper beyond its printed digits.
"""

from __future__ import annotations

import numpy as np

SPEED_RATIO_FORMS = ("exact", "second-order", "paper")


def _arm_in_driven_frame(tau, alpha0, delta0):
    """Components (a, b, c) of the driving arm a1 in the undeflected driven frame xyz."""
    ca, sa, cd, sd = np.cos(alpha0), np.sin(alpha0), np.cos(delta0), np.sin(delta0)
    ct, st = np.cos(tau), np.sin(tau)
    return ca * ct, sa * sd * ct + cd * st, sa * cd * ct - sd * st


def driven_angle(tau, alpha0, delta0):
    """Exact driven-shaft rotation angle psi(tau), continuous (unwrapped), psi(0) = 0 for
    alpha0 = delta0 = 0."""
    a, b, _ = _arm_in_driven_frame(np.asarray(tau, dtype=float), alpha0, delta0)
    return np.unwrap(np.atleast_1d(np.arctan2(b, a))).reshape(np.shape(tau))


def p2_exact(tau, alpha0, delta0):
    """Exact speed ratio omega / Omega of the driven shaft."""
    a, b, _ = _arm_in_driven_frame(np.asarray(tau, dtype=float), alpha0, delta0)
    return np.cos(alpha0) * np.cos(delta0) / (a * a + b * b)


def p2_second_order(tau, alpha0, delta0):
    """Second-order expansion of the exact ratio; error O(angle^4)."""
    t2 = 2.0 * np.asarray(tau, dtype=float)
    return 1.0 + 0.5 * (alpha0**2 - delta0**2) * np.cos(t2) - alpha0 * delta0 * np.sin(t2)


def p2_paper(tau, alpha0, delta0):
    """Eq 6 exactly as printed (mean 1 - (alpha0^2 + delta0^2)/2, see module docstring)."""
    t2 = 2.0 * np.asarray(tau, dtype=float)
    return (
        1.0
        - 0.5 * alpha0**2 * (1.0 - np.cos(t2))
        - 0.5 * delta0**2 * (1.0 + np.cos(t2))
        - alpha0 * delta0 * np.sin(t2)
    )


def p1_paper(tau, alpha0, delta0):
    """Eq 28 exactly as printed (the reciprocal of eq 6 to second order)."""
    t2 = 2.0 * np.asarray(tau, dtype=float)
    return (
        1.0
        + 0.5 * alpha0**2 * (1.0 - np.cos(t2))
        + 0.5 * delta0**2 * (1.0 + np.cos(t2))
        + alpha0 * delta0 * np.sin(t2)
    )


def speed_ratios(tau, alpha0, delta0, form="exact"):
    """(p1, p2) at ``tau`` for one of :data:`SPEED_RATIO_FORMS`."""
    if form == "exact":
        p2 = p2_exact(tau, alpha0, delta0)
        return 1.0 / p2, p2
    if form == "second-order":
        p2 = p2_second_order(tau, alpha0, delta0)
        t2 = 2.0 * np.asarray(tau, dtype=float)
        p1 = 1.0 - 0.5 * (alpha0**2 - delta0**2) * np.cos(t2) + alpha0 * delta0 * np.sin(t2)
        return p1, p2
    if form == "paper":
        return p1_paper(tau, alpha0, delta0), p2_paper(tau, alpha0, delta0)
    raise ValueError(f"speed_ratio must be one of {SPEED_RATIO_FORMS}, got {form!r}")


def tilt_spin(tau, alpha0, delta0):
    """Spin of the driven shaft per unit tilt rate of its root, at the undeflected joint:
    ``c(tau)`` with ``d(spin)/dtau = c . d(u0', v0')/dtau`` (u0', v0' the root slopes).

    The cross turns about the driving arm a1; a tilt rate of the shaft axis k needs a turn
    rate about a1 of ``(b u0'' - a v0'') / (a^2 + b^2)`` (``(a, b, c) = a1`` in the driven
    frame; the arm a2 takes the rest), and that turn spins the shaft by ``a1 . k = c`` of it:
    ``c(tau) = c / (a^2 + b^2) (b, -a)``, of length ``tan chi`` (chi the arm's lean out of
    the shaft's cross-section). Zero for a straight joint; period pi. Shape (2,) + tau.shape."""
    a, b, c = _arm_in_driven_frame(np.asarray(tau, dtype=float), alpha0, delta0)
    r = c / (a * a + b * b)
    return np.stack([r * b, -r * a])


def tilt_spin_mean(alpha0, delta0, samples: int = 256):
    """Mean over a turn of ``c c^T`` (:func:`tilt_spin`), 2 x 2: the tensor by which the
    shaft's polar inertia becomes a root rotary inertia (anisotropic: for equal joint angles
    its axes are the diagonals). The integrand is a trigonometric polynomial in tau for small
    angles; 256 samples of its period pi are exact to round-off for any joint angle below
    the limit."""
    t = np.arange(samples) * np.pi / samples
    cv = tilt_spin(t, alpha0, delta0)
    return np.einsum("it,jt->ij", cv, cv) / samples


def moving_frame(beta, gamma):
    """Rotation xyz <- x2y2z2: Ry(beta) Rx(gamma); columns are i2, j2, k2 in xyz."""
    cb, sb, cg, sg = np.cos(beta), np.sin(beta), np.cos(gamma), np.sin(gamma)
    return np.array([[cb, sb * sg, sb * cg], [0.0, cg, -sg], [-sb, cb * sg, cb * cg]])


def joint_cosine(beta, gamma, alpha0, delta0):
    """k2 . K: cosine of the total angle between the driven and driving shaft axes."""
    ca, sa, cd, sd = np.cos(alpha0), np.sin(alpha0), np.cos(delta0), np.sin(delta0)
    cb, sb, cg, sg = np.cos(beta), np.sin(beta), np.cos(gamma), np.sin(gamma)
    return -sa * sb * cg - ca * sd * sg + ca * cd * cb * cg


def _arm_in_moving_frame(tau, beta, gamma, alpha0, delta0):
    """Components of a1 in x2y2z2 (``Rm^T R0^T a1``); the third is ``a1 . k2``."""
    a, b, c = _arm_in_driven_frame(tau, alpha0, delta0)
    cb, sb, cg, sg = np.cos(beta), np.sin(beta), np.cos(gamma), np.sin(gamma)
    return (cb * a - sb * c, sb * sg * a + cg * b + cb * sg * c, sb * cg * a - sg * b + cb * cg * c)


def joint_moment(tau, beta, gamma, alpha0, delta0):
    """Exact moment M e_n of the joint on the driven shaft, over T0, in x2y2z2 components.

    ``M = T0 / (e_n . K)`` (eq 18) with the exact e_n. Returns ``(m_x2, m_y2, m_z2)``; scalars
    or arrays broadcasting together. m_z2 is the transmitted torque ratio along the shaft.
    """
    ax2, ay2, az2 = _arm_in_moving_frame(tau, beta, gamma, alpha0, delta0)
    # M e_n = T0 eps / (k2.K) * (k2 - c a1) / eps
    scale = 1.0 / joint_cosine(beta, gamma, alpha0, delta0)
    return -az2 * ax2 * scale, -az2 * ay2 * scale, (1.0 - az2 * az2) * scale


def crosspiece_normal(tau, beta, gamma, alpha0, delta0):
    """Exact unit normal e_n of the crosspiece in x2y2z2 components (cf. eqs 13-16)."""
    ax2, ay2, az2 = _arm_in_moving_frame(tau, beta, gamma, alpha0, delta0)
    eps = np.sqrt(ax2 * ax2 + ay2 * ay2)
    return np.stack(np.broadcast_arrays(-az2 * ax2 / eps, -az2 * ay2 / eps, eps))
