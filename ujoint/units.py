"""Display units: SI inside the code, degrees, millimetres and rpm only in plots and
reports. Every conversion for display goes through here."""

from __future__ import annotations

import math

DEG_PER_RAD = math.degrees(1.0)
MM_PER_M = 1e3
RPM_PER_RAD_S = 60.0 / (2.0 * math.pi)

# output name (or name before '@') -> (display scale, display unit)
_UNITS = {"gamma": (DEG_PER_RAD, "deg"), "beta": (DEG_PER_RAD, "deg"),
          "U": (MM_PER_M, "mm"), "V": (MM_PER_M, "mm"), "spin": (1.0, "ratio"),
          "torque": (1.0, "N m"), "load_torque": (1.0, "N m")}


def display_unit(name: str):
    """(scale, unit) that turns output ``name`` from SI into its report unit."""
    return _UNITS.get(name.split("@")[0], (1.0, "SI"))


def rpm(omega):
    """Shaft speed in rpm from rad/s."""
    return omega * RPM_PER_RAD_S
