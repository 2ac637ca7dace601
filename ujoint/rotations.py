"""Elementary rotation matrices (right-handed, active: ``R @ v`` turns v) and unit vectors,
shared by the models that build frames (multibody geometry, the exact Hooke joint)."""

from __future__ import annotations

import numpy as np


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation(axis, angle):
    """The rotation by ``angle`` about the unit ``axis`` (Rodrigues: I + sin K + (1 - cos) K^2)."""
    k = np.asarray(axis, dtype=float)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * K @ K


def unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)
