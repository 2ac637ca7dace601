"""The README's headline numbers, computed afresh (shared by tests/test_golden.py and
regenerate.py).

Each entry: ``key -> (value, printed, file)``: the number, the text printed for it (its
format) and the page that prints it (the README or a page of docs/). ``regenerate.py``
writes them to ``headline.json``, which is reviewed like code; the test recomputes every
value and compares it with the file (and the file's printed text with the page), so a
headline number cannot move without the file, and no page can drift from the file.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from comparisons import points
from comparisons.paper import name_zones
from comparisons.safety import box_safety
from reduced_models import FlexibleLinear, RigidLinear, RigidNonlinear
from reduced_models.fe import FiniteElementShaft
from reduced_models.flutter import follower_flutter_limit, pair_flutter_gamma
from reduced_models.frequencies import natural_frequencies
from reduced_models.hooke_exact import RigidExactHooke
from reduced_models.multipliers import multipliers
from reduced_models.orbit import orbit_multipliers
from reduced_models.response import simulate
from reduced_models.stability import floquet, zones
from reduced_models.validity import rigid_mismatch
from ujoint.cases import load_case


def _pct(ours, paper):
    return f"{100 * (ours / paper - 1):+.2f} %"


RESULTS, TORQUE, VALIDATE = "docs/results.md", "docs/torque.md", "docs/validate.md"
IDEAL, FLUTTER, README = "docs/idealization.md", "docs/flutter.md", "README.md"
DRIVELINES = "docs/drivelines.md"
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def compute() -> dict:
    """Every headline number as (value, printed, file)."""
    return {k: (v, p, _file(k)) for k, (v, p) in _numbers().items()}


def _file(key: str) -> str:
    if key.startswith("driveline "):
        return DRIVELINES
    if key.startswith("readme "):
        return README
    if key.startswith(("lab exact", "lab tilt-spin")):
        return IDEAL
    if key.startswith(("lab flutter", "lab material")):
        return FLUTTER
    if "bending pair growth" in key:
        return TORQUE
    if "fig15" in key:
        return VALIDATE
    return RESULTS


def _numbers() -> dict:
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
    # Fig 15: reduced non-linear peak |gamma|, the first overshoot of the spiral onto the
    # period-2 orbit (reached within 250 revolutions: a 600-revolution run gives every digit)
    x0 = np.radians([1.0, 1.0, 0.0, 0.0])
    nl = simulate(RigidNonlinear(points.straight(lab)), 0.067, 0.0002, 250, x0)
    peak = math.degrees(nl.peak("gamma"))
    out["lab fig15 reduced non-linear peak deg"] = (peak, f"{peak:.3f}")
    # the load laws at the angled joint (zone I centre, Gamma = 0.0008), each model about its
    # own steady motion: the exact Hooke joint
    for bearing, law in (("moving-axes", "driving-torque"), ("fixed-axes", "nominal-power"),
                         ("fixed-axes", "constant")):
        c = lab.with_idealization(bearing=bearing, load_law=law)
        g = float(orbit_multipliers(RigidExactHooke(c), 0.066938, 0.0008).growth_per_revolution[0])
        out[f"lab exact zone I {bearing} {law}"] = (g, f"| {g:.6f} ")
        if law == "driving-torque":  # the paper's law: the README's headline and example
            out["readme lab exact zone I"] = (g, f"zone I grows {g:.6f} per revolution")
            out["readme example zone I"] = (g, f"# {g:.4f}")
    # flutter pair by pair: the closed-form limit and the onset with N = 8 at nu = 0.08
    lim = follower_flutter_limit(lab)
    out["lab flutter limit"] = (lim, f"{lim:.4g}")
    g8 = float(pair_flutter_gamma(FlexibleLinear(lab, 8), 0.08, gamma_max=0.01).min())
    out["lab flutter onset N=8 nu=0.08"] = (g8, f"{g8:.4g}")
    out["readme lab flutter limit"] = (lim, f"{lim:.4g} for the laboratory")
    out["readme example flutter limit"] = (lim, f"# {lim:.4g}")
    out["readme lab flutter onset N=8"] = (g8, f"({g8:.4g} at N = 8, nu = 0.08)")
    # validity of the rigid model: its bearing frequencies against the flexible shaft's
    d_lab = rigid_mismatch(lab)
    d_tube = rigid_mismatch(load_case(str(EXAMPLES / "tube.toml")))
    out["readme lab rigid mismatch"] = (d_lab, f"laboratory {100 * d_lab:.2g} % off")
    out["readme tube rigid mismatch"] = (d_tube, f"example {100 * d_tube:.2g} %: not valid")
    # the report's safety summary: the worst growth in the laboratory's practical box
    w = box_safety(lab)["worst"]["growth_per_revolution"]
    out["readme lab box worst growth"] = (w, f"{w:+.2f} per revolution")
    # material damping 0.5 %: the first pair just below the first bending critical speed
    cm = lab.replace(material_damping_ratio=0.005)
    crit = float(natural_frequencies(FlexibleLinear(cm, 4)).nu_n[2])
    gm = float(pair_flutter_gamma(FlexibleLinear(cm, 4), 0.999 * crit, gamma_max=1.0)[1])
    out["lab material damping 0.5 % pair 1 at 0.999 critical"] = (gm, f"{gm:.2g} |")
    # the tilt-spin coupling: the FE shaft's pair near 18 under the beam's law
    tc = lab.with_idealization(load_law="nominal-power", bearing="fixed-axes", torsion="elastic")
    r = multipliers(FiniteElementShaft(tc, elements=16, modes=12), 0.08, 3e-5)
    sel = (r.mode_nu_n > 17) & (r.mode_nu_n < 19.5)
    hi, lo = sorted(set(np.round(r.growth_per_revolution[sel], 7)), reverse=True)[:2]
    out["lab tilt-spin pair 18 fe nominal-power"] = (float(hi), f"| {hi:.5f}, {lo:.5f} |")
    # drivelines (docs/drivelines.md): the built-in propeller shafts' exact kinematics
    from ujoint.driveline_case import kinematics, load_driveline

    z = kinematics(load_driveline("propshaft-z"))
    tube = z.shafts[0]
    out["driveline tube speed range"] = (tube["max"], f"{tube['min']:.6f} .. {tube['max']:.6f}")
    c = tube["pinned_critical_rpm"]
    out["driveline tube pinned critical rpm"] = (c, f"critical at {c:.0f} rpm")
    out["driveline tube 2x rpm"] = (c / 2, f"meet it at {c / 2:.0f} rpm")
    from reduced_models.torsion import TorsionLinear

    d = load_driveline("propshaft-z")
    f4, f16 = (d.rpm(natural_frequencies(TorsionLinear(d, segments=n)).nu_n)
               for n in (4, 16))
    out["driveline torsion frequencies"] = (float(f4[1]), (
        f"{f4[0]:.0f}, {f4[1]:.0f} and {f4[2]:.0f} rpm"))
    change = abs(f16[1] / f4[1] - 1.0)
    out["driveline torsion second change"] = (float(change), f"{100 * change:.1f} %")
    # the tube bending between the joints: the combination zone (no half-critical zone:
    # the one once printed was the unrelieved 4 Omega part of k G G^T, reduced_models/
    # driveline_lateral.py)
    from reduced_models.driveline_lateral import DrivelineLateral

    lat = DrivelineLateral(d)
    out["driveline tube rayleigh rpm"] = (float(lat.spans[0].nu_n[0]),
                                          f"at {d.rpm(lat.spans[0].nu_n[0]):.0f} rpm at rest")
    zs = zones(lat, d.gamma_max, 0.57, 0.61, n_scan=41).intervals
    out["driveline combination zone"] = (zs[0].centre, f"{d.rpm(zs[0].nu_lo):.0f} .. "
                                         f"{d.rpm(zs[0].nu_hi):.0f} rpm")
    g = 2.0 * math.log(floquet(lat, zs[0].centre, d.gamma_max).spectral_radius[0])
    out["driveline combination growth"] = (g, f"{g:.2e} per revolution")
    r = kinematics(load_driveline("propshaft-phase-error")).residual
    out["driveline phase error fluctuation"] = (r["fluctuation"], f"| {r['fluctuation']:.3e} |")
    out["driveline phase error angles"] = (r["equivalent_angle_deg"], (
        f"{r['equivalent_angle_deg']:.4f} / {r['second_order_deg']:.4f} deg"))
    return out
