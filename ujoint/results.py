"""Result objects shared by every model family (reduced and multibody).

Outputs are kept in SI (angles in rad, displacements in m, torques in N m, speed ratios
dimensionless); :func:`display_unit` gives the scale and unit used in reports and plots.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

# output name (or name before '@') -> (display scale, display unit)
_UNITS = {"gamma": (np.degrees(1.0), "deg"), "beta": (np.degrees(1.0), "deg"),
          "U": (1e3, "mm"), "V": (1e3, "mm"), "spin": (1.0, "ratio"),
          "torque": (1.0, "N m"), "load_torque": (1.0, "N m")}


def display_unit(name: str):
    """(scale, unit) that turns output ``name`` from SI into its report unit."""
    return _UNITS.get(name.split("@")[0], (1.0, "SI"))


@dataclass
class ResponseResult:
    """Time series of one run against the driving angle ``tau = Omega t``.

    ``outputs``: gamma, beta (rad), U@Z, V@Z (m) and, for the multibody models, the driven
    spin ratio ``spin = omega / Omega`` and the driving torque ``torque`` (N m).
    """

    case: str
    model: str
    nu: float
    gamma: float
    tau: np.ndarray
    x: np.ndarray
    outputs: dict
    settings: dict = field(default_factory=dict)

    @property
    def revolutions(self) -> np.ndarray:
        return self.tau / (2.0 * np.pi)

    def window(self, fraction: float = 0.2):
        """Boolean mask of the last ``fraction`` of the run."""
        r = self.revolutions
        return r >= r[-1] - fraction * (r[-1] - r[0])

    def amplitude(self, name: str, fraction: float = 0.2) -> float:
        """Half the peak-to-peak of output ``name`` over the last ``fraction`` of the run."""
        y = self.outputs[name][self.window(fraction)]
        return 0.5 * float(np.max(y) - np.min(y))

    def peak(self, name: str, fraction: float = 1.0) -> float:
        """Largest |output| over the last ``fraction`` of the run."""
        return float(np.max(np.abs(self.outputs[name][self.window(fraction)])))

    def mean(self, name: str, fraction: float = 0.2) -> float:
        return float(np.mean(self.outputs[name][self.window(fraction)]))

    def summary(self) -> dict:
        out = {"case": self.case, "model": self.model, "nu": self.nu, "gamma": self.gamma,
               "revolutions": float(self.revolutions[-1]), **self.settings}
        for k in self.outputs:
            scale, unit = display_unit(k)
            unit = unit.replace(" ", "")
            out[f"{k}_peak_{unit}"] = scale * self.peak(k)
            out[f"{k}_final_amplitude_{unit}"] = scale * self.amplitude(k)
            out[f"{k}_final_mean_{unit}"] = scale * self.mean(k)
        return out

    def save(self, path):
        np.savez(path, tau=self.tau, x=self.x, case=self.case, model=self.model, nu=self.nu,
                 gamma=self.gamma, **{f"out_{k}": v for k, v in self.outputs.items()})

    def plot(self, names=None, ax=None):
        from .plotting import plot_response

        return plot_response(self, names=names, ax=ax)


@dataclass
class FrequencyResult:
    """Natural frequencies nu_n = omega_n / Omega0 (ascending) at speed ratio ``nu``."""

    case: str
    model: str
    nu: float
    nu_n: np.ndarray
    damping_ratio: np.ndarray
    whirl: list[str]
    extras: dict = field(default_factory=dict)

    def to_dict(self):
        return {
            "case": self.case,
            "model": self.model,
            "nu": self.nu,
            "nu_n": [float(x) for x in self.nu_n],
            "damping_ratio": [float(x) for x in self.damping_ratio],
            "whirl": list(self.whirl),
            **self.extras,
        }
