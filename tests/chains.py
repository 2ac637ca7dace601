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
