"""Kinematics of a driveline: a chain of Hooke joints between straight shafts.

Geometry. Shaft 0 is the driver, spinning at a constant rate about the fixed axis Z; its
cross arm at joint 1 is ``a_1 = (cos tau, sin tau, 0)`` (the single-joint model's
convention, :mod:`reduced_models.kinematics`). Each shaft j has a fixed (not spinning) frame
``F_j`` whose third column is its axis ``k_j``. Joint j bends the axis of shaft j - 1 by its
angle ``beta_j`` towards the direction at ``plane_j`` about that axis (from the first column
of ``F_{j-1}``): ``F_j = F_{j-1} Rz(plane_j) Ry(beta_j) Rz(-plane_j)``. A Z arrangement of
two joints in one plane is (beta, 0), (beta, pi): the output parallel to the input; a W is
(beta, 0), (beta, 0).

The cross of joint j has the arm ``a_j`` on the incoming shaft's fork and the arm ``b_j``
on the outgoing shaft's: ``b_j = k_j x a_j / |k_j x a_j|`` (perpendicular to the arm and the
axis). On an intermediate shaft j its second fork holds the next joint's arm, at the
**yoke phase** ``phase_{j+1}`` about ``k_j`` from the first fork's arm: ``a_{j+1} =
R(k_j, phase_{j+1}) b_j``. Phase 0 is "in phase": both forks of the shaft in one plane. Joint
1's phase turns the driver's arm instead (it moves only the origin of tau).

Exact results (no series): every shaft's angle (the angle of its fork arm in its frame,
unwrapped) and speed ratio ``omega_j / Omega``, from ``d a_j / d tau = w_{j-1} k_{j-1} x
a_j`` and the derivative of the normalized cross product, so the speeds are exact to
round-off at any angles and phases. Over one turn the output's speed fluctuation and its
**equivalent residual angle**: the one joint whose fluctuation ``1 / cos b - cos b`` is the
same. Beside it the industry's second-order sum: each joint's 2 Omega fluctuation
``beta_j^2 / 2 cos 2 theta_j`` as a phasor with the sign its position in the chain gives
(:func:`second_order_residual_angle`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .case import JOINT_LIMIT_DEG
from .errors import InputError
from .rotations import rot_y, rot_z, rotation


@dataclass(frozen=True)
class Joint:
    """One Hooke joint of a chain: its bend ``angle``, the ``plane`` of the bend about the
    incoming shaft's axis and the yoke ``phase`` of its arm on the incoming shaft (rad)."""

    angle: float
    plane: float = 0.0
    phase: float = 0.0

    @classmethod
    def from_degrees(cls, angle: float, plane: float = 0.0, phase: float = 0.0) -> "Joint":
        return cls(math.radians(angle), math.radians(plane), math.radians(phase))

    @classmethod
    def from_paper(cls, alpha0: float, delta0: float) -> "Joint":
        """The single joint of the paper's geometry (driven frame ``Ry(alpha0) Rx(delta0)``,
        rad): the same driven axis, hence the same speed ratio (the frames differ by a turn
        about that axis, which moves only the origin of the driven angle)."""
        k = rot_y(alpha0) @ np.array([0.0, -math.sin(delta0), math.cos(delta0)])
        return cls(math.acos(min(1.0, k[2])), math.atan2(k[1], k[0]) if k[2] < 1.0 else 0.0)


@dataclass(frozen=True)
class ChainKinematics:
    """Every shaft's angle and speed ratio at the driver angles ``tau`` (rows: shaft 0, the
    driver, to shaft n, the output)."""

    tau: np.ndarray
    angle: np.ndarray
    speed: np.ndarray
    arms: tuple = ()  # per joint (a_j, b_j), each (3, N): the cross's two arms


class Chain:
    """An ordered chain of joints (:class:`Joint`) from the driver to the output shaft."""

    def __init__(self, joints, source: str = "driveline"):
        joints = tuple(joints)
        if not joints:
            raise InputError(f"{source}: a driveline needs at least one joint")
        for i, j in enumerate(joints, start=1):
            for name in ("angle", "plane", "phase"):
                if not math.isfinite(getattr(j, name)):
                    raise InputError(f"{source}: joint {i} {name} must be finite, got "
                                     f"{getattr(j, name)!r}")
            if not 0.0 <= math.degrees(j.angle) <= JOINT_LIMIT_DEG:
                raise InputError(f"{source}: joint {i} angle {math.degrees(j.angle):g} deg is "
                                 f"outside 0..{JOINT_LIMIT_DEG:g} deg")
        self.joints = joints
        self.source = source

    def frames(self) -> list[np.ndarray]:
        """The fixed frame of every shaft (columns: two cross-section axes, the shaft's axis)."""
        F = [np.eye(3)]
        for j in self.joints:
            F.append(F[-1] @ rot_z(j.plane) @ rot_y(j.angle) @ rot_z(-j.plane))
        return F

    def kinematics(self, tau) -> ChainKinematics:
        """Exact angles and speed ratios of every shaft at driver angles ``tau`` (rad)."""
        tau = np.atleast_1d(np.asarray(tau, dtype=float))
        F = self.frames()
        p0 = self.joints[0].phase
        a = np.stack([np.cos(tau + p0), np.sin(tau + p0), np.zeros_like(tau)])  # (3, N)
        w = np.ones_like(tau)
        angles, speeds, arms = [tau.copy()], [w.copy()], []
        for j, joint in enumerate(self.joints, start=1):
            k_in, k = F[j - 1][:, 2], F[j][:, 2]
            da = w * np.cross(k_in, a, axis=0)
            c = np.cross(k, a, axis=0)
            dc = np.cross(k, da, axis=0)
            n = np.linalg.norm(c, axis=0)
            b = c / n
            db = (dc - b * np.sum(b * dc, axis=0)) / n
            w = np.einsum("i,in->n", k, np.cross(b, db, axis=0))
            ang = np.arctan2(F[j][:, 1] @ b, F[j][:, 0] @ b)
            angles.append(np.unwrap(ang) if ang.size > 1 else ang)
            speeds.append(w)
            arms.append((a, b))
            if j < len(self.joints):  # the next joint's arm, on this shaft's second fork
                a = _turn(k, self.joints[j].phase, b)
        return ChainKinematics(tau, np.array(angles), np.array(speeds), tuple(arms))

    def speed(self, tau, shaft: int = -1):
        """Speed ratio of one shaft (default the output) at ``tau``."""
        return self.kinematics(tau).speed[shaft]

    def fluctuation(self, shaft: int = -1, samples: int = 720) -> dict:
        """The speed fluctuation of ``shaft`` over a turn: its largest and least speed ratio
        (each located by Brent's method from the best of ``samples`` points), their
        difference over the mean (the mean ratio of every shaft is exactly 1), and the
        equivalent residual angle (deg) of :func:`equivalent_angle`."""
        hi, lo = extremes(lambda t: self.speed(t, shaft), samples)
        f = hi - lo
        return {"max": hi, "min": lo, "fluctuation": f, "equivalent_angle_deg": equivalent_angle(f)}

    def second_order_residual_angle(self) -> float:
        """The industry's estimate of the output's equivalent residual angle (deg): the
        phasor sum of the joints' 2 Omega fluctuations ``beta_j^2 e^(2i theta_j)``, with
        ``theta_j`` the angle of joint j's incoming arm from its bend plane at tau = 0 to
        zeroth order in the angles (each joint turns it by a quarter turn, so the signs
        alternate along the chain; the phases and planes shift it). Error O(angle^4)."""
        total, arm = 0j, self.joints[0].phase
        for j, joint in enumerate(self.joints):
            if j > 0:
                arm += 0.5 * math.pi + joint.phase
            total += joint.angle ** 2 * np.exp(2j * (arm - joint.plane))
        return math.degrees(math.sqrt(abs(total)))


def extremes(f, samples: int, flat: float = 1e-13) -> tuple[float, float]:
    """(largest, least) of ``f(tau)`` (arrays in, arrays out; 2 pi periodic) over a turn:
    each located by Brent's method to 1e-12 in tau from the best of ``samples`` points; a
    function flatter than ``flat`` over the samples (constant to round-off) is not refined."""
    from scipy.optimize import minimize_scalar

    t = np.linspace(0.0, 2.0 * math.pi, samples, endpoint=False)
    s = np.asarray(f(t))
    h = t[1] - t[0]
    refine = np.ptp(s) >= flat

    def extreme(sign):
        i = int(np.argmax(sign * s))
        if not refine:
            return float(s[i])
        r = minimize_scalar(lambda x: -sign * float(f(np.array([x]))[0]),
                            bounds=(t[i] - h, t[i] + h), method="bounded",
                            options={"xatol": 1e-12})
        return float(sign * -r.fun)

    return extreme(1.0), extreme(-1.0)


def equivalent_angle(fluctuation: float) -> float:
    """The single joint's angle (deg) whose speed fluctuation ``1 / cos b - cos b`` (its
    ratio runs from cos b to 1 / cos b) is ``fluctuation``."""
    if not (math.isfinite(fluctuation) and fluctuation >= 0.0):
        raise InputError(f"equivalent_angle: fluctuation must be >= 0, got {fluctuation!r}")
    c = 0.5 * (math.sqrt(fluctuation ** 2 + 4.0) - fluctuation)
    return math.degrees(math.acos(min(1.0, c)))


def _turn(axis, angle, v):
    """``v`` (3, N) turned by ``angle`` about the unit ``axis``."""
    return v if angle == 0.0 else rotation(axis, angle) @ v
