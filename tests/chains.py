"""Driveline case texts and helpers shared by the torsion tests (test_torsion.py,
test_torsion_multibody.py)."""

from ujoint.cases import BUILTIN_DRIVELINES, read_text
from ujoint.driveline_case import parse_driveline

HEAD = 'name = "t"\ndescription = "torsion test"\n'
RANGE = "[operating_range]\nrpm_max = 5000.0\n"


def shaft(name, length, ro, ri, support=None):
    s = (f'[[shaft]]\nname = "{name}"\nlength = {length}\nyoungs_modulus = 2.07e11\n'
         f"density = 7850.0\nouter_radius = {ro}\ninner_radius = {ri}\n")
    return s + (f'support = "{support}"\n' if support else "")


def joint(deg, plane=0.0):
    return f"[[joint]]\nangle_deg = {deg}\nplane_deg = {plane}\n"


TUBE = shaft("tube", 1.4, 0.0381, 0.0360)
PINION = shaft("pinion", 0.6, 0.02, 0.0, "rigid")


def two_joints(b1, b2, extra=""):
    return parse_driveline(HEAD + joint(b1) + TUBE + joint(b2, 180.0) + PINION + extra + RANGE)


def rig(deg):
    """The built-in Z propeller shaft on its rig (a motor on a coupling of 2000 N m / rad,
    the input yoke 0.02 kg m^2, a dynamometer of 0.1 kg m^2 taking 100 N m), its joints at
    ``deg``."""
    text = read_text("propshaft-z", BUILTIN_DRIVELINES, "driveline")[0]
    return parse_driveline(text.replace("angle_deg = 3.0", f"angle_deg = {deg}"))


def m_floquet(m, nu, gamma):
    """The largest Floquet multiplier of a reduced model ``m``."""
    from reduced_models.stability import floquet

    return floquet(m, nu, gamma).multipliers[0]


def assert_multibody_zone_edges(d, lo, hi, rel=1e-3):
    """The Exudyn chain of driveline ``d`` brackets the reduced model's principal zone
    ``(lo, hi)`` at no torque to ``rel``: unstable just inside each edge, stable just
    outside (its spectral radius against 1 + 1e-7, the map's resolution)."""
    from multibody.driveline import ExudynTorsion, period_map

    e = ExudynTorsion(d)

    def unstable(nu):
        return period_map(e, nu, 0.0).spectral_radius > 1.0 + 1e-7

    for edge, inward in ((lo, 1.0), (hi, -1.0)):
        assert unstable(edge * (1.0 + rel * inward))
        assert not unstable(edge * (1.0 - rel * inward))


def second_zone_middle(d):
    """(the middle of the principal zone of the second mode of driveline ``d`` under its
    load's torque, by the linear model, and the linear model's multipliers' moduli there,
    largest first)."""
    import numpy as np

    from reduced_models.frequencies import natural_frequencies
    from reduced_models.stability import zones
    from reduced_models.torsion import TorsionLinear

    m = TorsionLinear(d)
    nu2 = natural_frequencies(m).nu_n[1]
    z = zones(m, d.gamma_max, 0.98 * nu2, 1.02 * nu2, n_scan=201).intervals
    assert len(z) == 1 and z[0].label == "nu2/1"
    return z[0].centre, np.sort(np.abs(m_floquet(m, z[0].centre, d.gamma_max)))[::-1]
