"""Energy and power balance of a multibody run (rigid driven shaft).

Over a run, the work of the driving constraint ``W_d = int T_d Omega dt`` and of the load
``W_L = -int T_L omega dt`` (omega: the shaft's spin about the load's axis: its own for the
follower load, the global z axis for the axial one) go into the kinetic
energy of the cross and the driven shaft (the driving shaft turns at constant speed), the
bearing springs ``(kx x^2 + ky y^2) / 2`` and the dampers ``D = int (cx x'^2 + cy y'^2) dt``:

    W_d + W_L - D = Delta(KE + PE).

Integrals are trapezoidal over the sensor samples, so the residual measures both the
integrator's energy error (generalized-alpha dissipates O((omega h)^3)) and the quadrature;
sample every step (``samples_per_rev = steps_per_rev``) for a tight balance.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import cumulative_trapezoid

from ujoint.errors import InputError


@dataclass
class EnergyBalance:
    t: np.ndarray
    kinetic: np.ndarray
    potential: np.ndarray
    drive_work: np.ndarray
    load_work: np.ndarray
    dissipated: np.ndarray

    @property
    def residual(self) -> np.ndarray:
        """W_d + W_L - D - Delta(KE + PE); zero for an exact solution."""
        e = self.kinetic + self.potential
        return self.drive_work + self.load_work - self.dissipated - (e - e[0])

    @property
    def scale(self) -> float:
        """Reference for a relative residual: the largest of the works, the dissipated
        energy and the mechanical energy content."""
        e = self.kinetic + self.potential
        return float(max(np.max(np.abs(self.drive_work)), np.max(np.abs(self.load_work)),
                         np.max(np.abs(self.dissipated)), np.max(np.abs(e))))

    def relative_residual(self) -> float:
        return float(np.max(np.abs(self.residual)) / self.scale)


def energy_balance(model, result) -> EnergyBalance:
    """Balance of a :func:`simulate.simulate` result of an ``exudyn-rigid`` model."""
    if model.shaft != "rigid":
        raise InputError("the energy balance is implemented for exudyn-rigid only (the beam's "
                         "strain energy is not exposed by its sensors)")
    c, raw = model.case, result.raw
    t = raw["end"][:, 0]
    Omega = result.nu * c.omega0
    m, l = c.mass, c.length
    w_loc = raw["spin"][:, 1:4]  # local angular velocity of the shaft
    v_com = raw["com_v"][:, 1:4]
    I_com = np.array([m * l**2 / 12.0, m * l**2 / 12.0, c.Jz])
    ke_shaft = 0.5 * m * np.sum(v_com**2, axis=1) + 0.5 * np.sum(I_com * w_loc**2, axis=1)
    ke_cross = 0.5 * model.cross_inertia * np.sum(raw["cross_omega"][:, 1:4] ** 2, axis=1)
    p, v = raw["end"][:, 1:4], raw["end_v"][:, 1:4]
    pe = 0.5 * (c.kx * p[:, 0] ** 2 + c.ky * p[:, 1] ** 2)
    p_drive = result.outputs["torque"] * Omega
    # the load's power is T_L times the spin about the load's own axis: the shaft's axis
    # (follower, body-fixed) or the global z axis (axial)
    spin = w_loc[:, 2] if model.load_type == "follower" else raw["omega"][:, 3]
    p_load = -result.outputs["load_torque"] * spin
    p_diss = c.cx * v[:, 0] ** 2 + c.cy * v[:, 1] ** 2
    if model.bearing_law != "fixed-axes" or model.load_type == "semitangential":
        raise InputError("the energy balance assumes the fixed-axes bearing law and a "
                         "follower or axial load")

    def integral(y):
        return cumulative_trapezoid(y, t, initial=0.0)

    return EnergyBalance(t=t, kinetic=ke_shaft + ke_cross, potential=pe,
                         drive_work=integral(p_drive), load_work=integral(p_load),
                         dissipated=integral(p_diss))
