"""The README's headline numbers, computed afresh (shared by tests/test_golden.py and
regenerate.py).

Each entry: ``key -> (value, printed)``: the number and the text the README prints for it
(its format). ``regenerate.py`` writes them to ``headline.json``, which is reviewed like
code; the test recomputes every value and compares it with the file (and the file's
printed text with the README), so a headline number cannot move without the file, and the
README cannot drift from the file.
"""

from __future__ import annotations

import math

import numpy as np

from comparisons import points
from comparisons.paper import name_zones
from reduced_models import FlexibleLinear, RigidLinear, RigidNonlinear
from reduced_models.frequencies import natural_frequencies
from reduced_models.multipliers import multipliers
from reduced_models.response import simulate
from reduced_models.stability import floquet, zones
from ujoint.cases import load_case


def _pct(ours, paper):
    return f"{100 * (ours / paper - 1):+.2f} %"


def compute() -> dict:
    lab, auto = load_case("lab"), load_case("automotive")
    out = {}
    for case, tag, ref in ((lab, "lab", (0.067, 0.121)), (auto, "automotive", (0.036, 0.074))):
        nu = natural_frequencies(RigidLinear(case)).nu_n[:2]
        for i in range(2):
            out[f"{tag} rigid nu_n{i + 1}"] = (float(nu[i]), f"{nu[i]:.5f} ({_pct(nu[i], ref[i])})")
    flex = natural_frequencies(FlexibleLinear(lab.replace(torque_form="paper"), 4)).nu_n
    for i, ref in ((2, 1.564), (3, 1.569)):
        out[f"lab flexible nu_n{i + 1}"] = (float(flex[i]), f"{flex[i]:.5f} ({_pct(flex[i], ref)})")
    # section 6: the rigid zones at Gamma = 0.0008, widths in rpm (paper in parentheses)
    z = name_zones(lab, zones(RigidLinear(lab), 0.0008, 0.015, 0.15).intervals)
    paper_rpm = {"IV": 47, "I": 18, "III": 54, "II": 11}
    for iv in z:
        if iv["paper_name"] in paper_rpm:
            n = iv["paper_name"]
            out[f"lab zone {n} width rpm"] = (iv["width_rpm"], f"{iv['width_rpm']:.1f} ({paper_rpm[n]})")
            out[f"lab zone {n} edges"] = (iv["nu_lo"], f"{iv['nu_lo']:.5f}..{iv['nu_hi']:.5f}")
    # growth check: Floquet rate at the centre of zone I (straight joint)
    zi = points.zone(lab, 0.0008)
    centre = 0.5 * (zi["nu_lo"] + zi["nu_hi"])
    g = float(floquet(RigidLinear(points.straight(lab)), centre, 0.0008).growth_per_revolution()[0])
    out["lab zone I growth per rev"] = (g, f"zone I {g:.5f}")
    # the torque-loaded shaft: first bending pair of the consistent flexible model (1/s)
    flexc = FlexibleLinear(points.straight(lab), 3)
    for nu in (0.003, 0.02):
        r = multipliers(flexc, nu, 0.0008).of_pair(1)
        out[f"lab first bending pair growth nu={nu}"] = (float(r), f"| {r:.4f} |")
    # Fig 15 (validate, full suite): reduced non-linear peak |gamma|, 600 revolutions
    x0 = np.radians([1.0, 1.0, 0.0, 0.0])
    nl = simulate(RigidNonlinear(points.straight(lab)), 0.067, 0.0002, 600, x0)
    peak = math.degrees(nl.peak("gamma"))
    out["lab fig15 reduced non-linear peak deg"] = (peak, f"{peak:.3f}")
    return out
