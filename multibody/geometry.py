"""Geometry of the multibody machine, independent of the reduced models.

Global frame: the undeflected driven frame xyz of the paper (Fig 2). The joint centre O is
the origin and the undeflected driven shaft lies along +z. The driving shaft spins about
``K = R0^T e_Z`` with ``R0 = Ry(alpha0) Rx(delta0)`` (the driven frame is the driving frame
turned by alpha0 about Y, then delta0 about x_i); its yoke arm starts along
``a1 = R0^T e_X``. The driven yoke arm is perpendicular to a1 and to the shaft axis k, so
the cross-piece arms are ``a1`` and ``a2 = unit(k x a1)``: the phase convention of the
paper's eqs 14-16.

Rigid-body velocity field of the joint: the cross turns with the driving shaft plus a rate
about a1, and with the driven shaft plus a rate about a2,
``Omega K + r1 a1 = w k + r2 a2``, a 3x3 linear system for (r1, r2, w). Dotting with the
cross normal ``e_n = a1 x a2`` gives the driven spin ``w = Omega (K.e_n) / (k.e_n)``
(:func:`nominal_speed_ratio` for the undeflected shaft).
"""

from __future__ import annotations

import math

import numpy as np

from ujoint.rotations import rot_x, rot_y, unit  # noqa: F401  (the frames' building blocks)


def driving_frame(alpha0: float, delta0: float) -> np.ndarray:
    """Columns: the driving yoke arm a1(0), K x a1(0), and the driving axis K (in xyz)."""
    return (rot_y(alpha0) @ rot_x(delta0)).T


def shaft_frame(gamma: float = 0.0, beta: float = 0.0) -> np.ndarray:
    """Shaft frame x2y2z2 in xyz: beta about y, then gamma about x1 (the paper's angles)."""
    return rot_y(beta) @ rot_x(gamma)


def angles_from_axis(k):
    """(gamma, beta) of a shaft whose axis (or chord) has direction ``k`` (..., 3).

    Inverse of ``k = (sin b cos g, -sin g, cos b cos g)``."""
    k = np.asarray(k, dtype=float)
    k = k / np.linalg.norm(k, axis=-1, keepdims=True)
    return -np.arcsin(np.clip(k[..., 1], -1.0, 1.0)), np.arctan2(k[..., 0], k[..., 2])


def cross_frame(a1, k) -> np.ndarray:
    """Cross-piece frame: columns a1, a2 = unit(k x a1), e_n = a1 x a2."""
    a1 = unit(a1)
    a2 = unit(np.cross(k, a1))
    return np.column_stack([a1, a2, np.cross(a1, a2)])


def joint_rates(Omega: float, K, a1, a2, k):
    """Solve ``Omega K + r1 a1 = w k + r2 a2``: returns (r1, r2, w)."""
    A = np.column_stack([a1, -np.asarray(a2), -np.asarray(k)])
    return np.linalg.solve(A, -Omega * np.asarray(K))


def nominal_speed_ratio(tau, alpha0: float, delta0: float):
    """omega / Omega of the undeflected driven shaft (k = e_z) at driving angle ``tau``.

    With ``a1 = cos(tau) a1(0) + sin(tau) K x a1(0)`` and ``rho^2 = a1x^2 + a1y^2``:
    ``a2 = (-a1y, a1x, 0) / rho``, ``e_n = a1 x a2 = (-a1z a1x, -a1z a1y, rho^2) / rho``, so
    ``e_n.k = rho`` and (``a1 . K = 0``) ``e_n.K = K_z / rho``: the ratio is ``K_z / rho^2``.
    """
    D = driving_frame(alpha0, delta0)
    ct, st = np.cos(tau), np.sin(tau)
    ax = ct * D[0, 0] + st * D[0, 1]
    ay = ct * D[1, 0] + st * D[1, 1]
    return D[2, 2] / (ax * ax + ay * ay)


def speed_ratio_function(alpha0: float, delta0: float):
    """Scalar, numpy-free form of :func:`nominal_speed_ratio` for per-step user functions."""
    D = driving_frame(alpha0, delta0)
    d00, d01, d10, d11, kz = (float(x) for x in (D[0, 0], D[0, 1], D[1, 0], D[1, 1], D[2, 2]))

    def ratio(tau: float) -> float:
        ct, st = math.cos(tau), math.sin(tau)
        ax, ay = ct * d00 + st * d01, ct * d10 + st * d11
        return kz / (ax * ax + ay * ay)

    return ratio


def joint_angle(alpha0: float, delta0: float) -> float:
    """Total angle between the driving axis K and the undeflected driven axis z."""
    return float(np.arccos(np.clip(driving_frame(alpha0, delta0)[2, 2], -1.0, 1.0)))
