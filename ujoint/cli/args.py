"""The command line's argument types: each refuses a bad value in one line naming the flag."""

from __future__ import annotations

import argparse
import math
import re
import sys

import numpy as np

from ..errors import InputError

# reduced_models.stability.METHODS, spelled out so that a command does not pay the engines'
# import (1.2 s) before parsing; tests/test_cli.py pins the two equal
METHODS = ("monodromy", "hill", "dop853")
# comparisons.validate.CHECKS' names, likewise (its import loads every model)
CHECK_NAMES = ("frequencies", "kinematics", "growth", "angled-joint", "zone-edge", "nonlinear",
               "forced", "flutter", "driveline-kinematics", "driveline-residual",
               "driveline-frequencies", "driveline-growth", "driveline-zones", "driveline-flutter",
               "driveline-combination")


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        # no abbreviations: a flag that was renamed must not be read as a prefix of another
        super().__init__(*args, **{"allow_abbrev": False, **kwargs})
        # a negative number in any form (-1e-4, -.5, -2.) and a value like -1:0.002:5 (a
        # range from a negative number) are values, not flags: they then get their own error
        # ("gamma must be finite and >= 0") instead of "expected one argument"
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-[\d.eE+-]*[:,]|^-(inf|nan)$", re.I)

    def error(self, message):  # one line, exit 2, no usage dump
        sys.stderr.write(f"ujoint: error: {message}\n")
        raise SystemExit(2)


def parse_range(text: str, name: str = "range"):
    """``A:B:N`` -> N points from A to B inclusive (N >= 1; N = 1 needs A == B)."""
    parts = text.split(":")
    if len(parts) != 3:
        raise InputError(f"--{name} must be A:B:N, got {text!r}")
    try:
        a, b = float(parts[0]), float(parts[1])
        n = int(parts[2])
    except ValueError:
        raise InputError(f"--{name} must be A:B:N with numbers A, B and an integer N, got {text!r}") from None
    if not (math.isfinite(a) and math.isfinite(b)):
        raise InputError(f"--{name}: A and B must be finite, got {text!r}")
    if n < 1 or n > 100_000:
        raise InputError(f"--{name}: N must lie in 1..100000, got {n}")
    if b < a or (n == 1 and a != b):
        raise InputError(f"--{name}: need A <= B (and A == B when N = 1), got {text!r}")
    return np.linspace(a, b, n)


def _number(name, strict):
    """argparse type: a finite number, > 0 when ``strict`` else >= 0."""
    bound = "> 0" if strict else ">= 0"

    def conv(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not math.isfinite(v) or v < 0 or (strict and v == 0):
            raise argparse.ArgumentTypeError(f"{name} must be finite and {bound}, got {text!r}")
        return v
    return conv


def _positive(name):
    return _number(name, strict=True)


def _non_negative(name):
    return _number(name, strict=False)


def _integer(name, lo, hi, step=1, why=""):
    """argparse type: an integer in lo..hi that is a multiple of ``step``."""
    what = f"a multiple of {step} in {lo}..{hi}" if step > 1 else f"an integer in {lo}..{hi}"

    def conv(text):
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if not lo <= n <= hi or n % step:
            raise argparse.ArgumentTypeError(f"{name} must be {what}{why}, got {n}")
        return n
    return conv


_terms = _integer("terms", 1, 40)
_segments = _integer("segments", 1, 200)
_workers = _integer("workers", 1, 1024)
_scan = _integer("scan", 3, 1_000_000)
_elements = _integer("elements", 2, 512, 2, " (a node at mid-span)")
_mode_count = _integer("modes", 1, 2000)


def _modes(text):
    """--modes: an integer, or (fe) converged / all."""
    if text in ("converged", "all"):
        return text
    return _mode_count(text)


_steps = _integer("steps-per-rev", 64, 100_000, 64, " (output is 64 samples per revolution)")


def _address(text):
    if "://" not in text or len(text.split("://", 1)[1]) < 1:
        raise argparse.ArgumentTypeError(f"scheduler must be an address like tcp://HOST:PORT, "
                                         f"got {text!r}")
    return text


def _pair(text):
    try:
        a, b = (float(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected two numbers 'A,B', got {text!r}") from None
    if not (math.isfinite(a) and math.isfinite(b)):
        raise argparse.ArgumentTypeError(f"values must be finite, got {text!r}")
    return a, b


# arguments that change how a command runs or where it writes, not what it computes
