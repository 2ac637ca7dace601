"""Result objects shared by every model family (reduced and multibody).

Outputs are kept in SI (angles in rad, displacements in m, torques in N m, speed ratios
dimensionless); :func:`display_unit` gives the scale and unit used in reports and plots.
"""

from __future__ import annotations

import math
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


@dataclass
class MultiplierResult:
    """Every multiplier of one point, sorted by modulus (largest first)."""

    case: str
    model: str
    nu: float
    gamma: float
    multipliers: np.ndarray  # complex (2n,)
    growth_per_revolution: np.ndarray
    growth_per_second: np.ndarray
    mode_nu_n: np.ndarray  # nu_n of the dominant at-rest mode of each eigenvector
    mode_index: np.ndarray  # its index (0-based, ascending nu_n)
    mode_share: np.ndarray  # its share of the eigenvector's energy
    error_estimate: float
    liouville_error: float
    settings: dict

    @property
    def spectral_radius(self) -> float:
        return float(abs(self.multipliers[0]))

    def of_mode(self, index: int) -> float:
        """Largest growth per second among the multipliers dominated by at-rest mode
        ``index`` (-inf if none is)."""
        sel = self.mode_index == index
        return float(np.max(self.growth_per_second[sel])) if np.any(sel) else -math.inf

    def of_pair(self, pair: int) -> float:
        """Largest growth per second of mode pair ``pair``: at-rest modes 2 pair and
        2 pair + 1 (the x- and y-plane modes of one order, ascending)."""
        return max(self.of_mode(2 * pair), self.of_mode(2 * pair + 1))

    def to_dict(self) -> dict:
        def num(x):  # strict JSON: null where there is no value
            return float(x) if np.isfinite(x) else None

        rows = [{"re": float(m.real), "im": float(m.imag), "modulus": float(abs(m)),
                 "growth_per_revolution": float(gr), "growth_per_second": float(gs),
                 "mode_nu_n": num(f), "mode_index": int(i) if i >= 0 else None,
                 "mode_share": num(s)}
                for m, gr, gs, f, i, s in zip(self.multipliers, self.growth_per_revolution,
                                              self.growth_per_second, self.mode_nu_n,
                                              self.mode_index, self.mode_share)]
        return {"case": self.case, "model": self.model, "nu": self.nu, "gamma": self.gamma,
                "spectral_radius": self.spectral_radius, "error_estimate": self.error_estimate,
                "liouville_error": self.liouville_error, "settings": self.settings,
                "multipliers": rows}
