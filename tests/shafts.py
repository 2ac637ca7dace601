"""Case files for drawn shafts, shared by the tests that generate them: the bearings set by
the rigid bearing frequencies and a damping ratio (:meth:`ujoint.cases.Case.with_damping_ratio`'s
relation), so that a drawn shaft is plausible whatever its size."""

import math


def bearings(length, outer, inner, E, rho, nu_y, kx_over_ky, zeta):
    """(kx, ky, cx, cy): springs that put the rigid bearing mode at ``nu_y`` Omega0 in y and
    ``sqrt(kx_over_ky)`` times that in x, each damped ``zeta``; and the scales (Omega0, J)."""
    area, moment = math.pi * (outer**2 - inner**2), math.pi / 4 * (outer**4 - inner**4)
    omega0 = (math.pi / length) ** 2 * math.sqrt(E * moment / (rho * area))
    J = rho * area * length**3 / 3
    ky = nu_y**2 * J * omega0**2 / length**2
    kx = kx_over_ky * ky
    scale = J * omega0 / length**2
    cx, cy = (2 * zeta * math.sqrt(k * length**2 / (J * omega0**2)) * scale for k in (kx, ky))
    return kx, ky, cx, cy, omega0, J


def case_text(name, description, length, outer, inner, E, rho, springs, joint_deg,
              nu_max, gamma_max, gamma_yield):
    """A case file; ``springs`` is (kx, ky, cx, cy) and ``joint_deg`` (alpha0, delta0)."""
    kx, ky, cx, cy = springs
    a0, d0 = joint_deg
    return f"""
name = "{name}"
description = "{description}"
[shaft]
length = {length!r}
youngs_modulus = {E!r}
density = {rho!r}
outer_radius = {outer!r}
inner_radius = {inner!r}
[bearing]
kx = {kx!r}
ky = {ky!r}
cx = {cx!r}
cy = {cy!r}
[joint]
alpha0_deg = {a0!r}
delta0_deg = {d0!r}
[operating_range]
nu_max = {nu_max!r}
gamma_max = {gamma_max!r}
gamma_yield = {gamma_yield!r}
"""
