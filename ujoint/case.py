"""A case: one physical system, its parameters and its derived groups.

This module is the single source of truth for parameters. Every model (reduced or
multibody) reads a :class:`Case`; every dimensionless group of the paper is a property of
:class:`Case` computed here and nowhere else.

Choices where the paper is inconsistent (docs/errata.md):

* ``I``: the stated ``area_moment`` is used when given (laboratory: 2.53e-11 m^4). It makes
  Omega0 = 283.6 rad/s, which reproduces the paper's own rpm conversions.
* ``eta``: the stated ``inertia_ratio`` is used when given; otherwise
  ``eta = 3 (Ro^2 + Ri^2) / (2 l^2)``. The flexible model's rotary and gyroscopic groups are
  derived from the same eta (``X4 = eta/3``, ``X3 = X4/2``), which equals the paper's
  ``R^2/(2 l^2)`` for a solid shaft with geometric eta, so that both models see one inertia.
* ``J = m l^2 / 3`` (a slender rod about its end). The torque pairs quoted in the paper imply
  J about 5 % lower (laboratory) and 10 % higher (automotive); we do not follow them.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from .errors import CaseError, InputError

# The speed ratio nu = Omega / Omega0 every analysis accepts. Below 1e-6 the paper's
# coefficients (M ~ nu^2) underflow towards denormals, where eigenvalue solvers crawl or
# fail; above 1e3 (a thousand times the first critical speed) no shaft exists.
NU_MIN, NU_MAX = 1e-6, 1e3


# A case's own speeds: a ratio above NU_CASE_LIMIT (20 times the first pinned-pinned
# critical speed) is a speed in rpm typed as a ratio (4500 rpm of the laboratory shaft is
# nu = 1.66); the analyses themselves accept up to NU_MAX.
NU_CASE_LIMIT = 20.0
# Gamma = T0 / (2 J Omega0^2) is the same multiple of the Greenhill torque 2 pi EI / l on every
# shaft: Greenhill is Gamma = 3 / pi^3 = 0.097 (J Omega0^2 = pi^4 EI / (3 l)). Above
# GAMMA_LIMIT (ten times that) a value is a torque in N m typed as the group.
GREENHILL_GAMMA = 3.0 / math.pi**3
GAMMA_LIMIT = 1.0


def gamma_problem(case: "Case", gamma: float) -> str | None:
    """None when ``gamma`` is a torque group the shaft can carry, else why not, in the
    user's terms (its torque in N m, the Greenhill torque, a likely slip)."""
    if not math.isfinite(gamma) or gamma < 0:
        return f"must be a finite number >= 0, got {gamma!r}"
    if gamma <= GAMMA_LIMIT:
        return None
    return (f"{gamma:g} is the torque group Gamma = T0 / (2 J Omega0^2), here "
            f"{case.torque(gamma):.3g} N m, {gamma / GREENHILL_GAMMA:.3g} times the shaft's "
            f"Greenhill buckling torque 2 pi EI / l = {case.torque(GREENHILL_GAMMA):.3g} N m "
            f"(Gamma {GREENHILL_GAMMA:.3f}); if {gamma:g} is a torque in N m, it is Gamma = "
            f"{case.gamma_from_torque(gamma):.3g}")


def nu_problem(case: "Case", nu: float) -> str | None:
    """None for a plausible speed ratio of ``case``, else why not (rpm typed as a ratio)."""
    if nu <= NU_CASE_LIMIT:
        return None
    return (f"{nu:g} is the speed ratio Omega / Omega0 (Omega0 = {case.rpm(1.0):.5g} rpm for this "
            f"shaft), {case.rpm(nu):.3g} rpm; if {nu:g} is in rpm, it is nu = "
            f"{case.nu_from_rpm(nu):.4g}")


JOINT_LIMIT_DEG = 45.0  # each joint angle, in a case file and on the command line


# ---- a circular tube's section (a case's shaft and a driveline's shafts) ------------------
def tube_area(outer_radius: float, inner_radius: float) -> float:
    return math.pi * (outer_radius**2 - inner_radius**2)


def tube_area_moment(outer_radius: float, inner_radius: float) -> float:
    return math.pi / 4.0 * (outer_radius**4 - inner_radius**4)


def shear_modulus_of(youngs_modulus: float, poisson_ratio: float) -> float:
    """G = E / (2 (1 + poisson)), Pa."""
    return youngs_modulus / (2.0 * (1.0 + poisson_ratio))


def joint_angle_ok(deg) -> bool:
    return bool(abs(float(deg)) < JOINT_LIMIT_DEG)


def check_nu(nu, what="nu", allow_zero=False):
    """InputError unless every value of ``nu`` lies in [NU_MIN, NU_MAX] (or is 0 when
    ``allow_zero``)."""
    import numpy as np

    a = np.asarray(nu, dtype=float)
    ok = np.isfinite(a) & (((a >= NU_MIN) & (a <= NU_MAX)) | ((a == 0) & allow_zero))
    if not np.all(ok):
        bad = float(a[~ok].ravel()[0])  # a Python float: no np.float64(...) in the message
        zero = "0 or " if allow_zero else ""
        raise InputError(f"{what} must be {zero}in [{NU_MIN:g}, {NU_MAX:g}], got {bad!r}")
    return nu


# A case may declare that it is one of the paper's machines (``reference = "..."``); only
# such a case is compared with the paper's printed numbers (comparisons/paper.py holds them).
# Its ``name`` is free text and never decides that.
REFERENCES = ("mazzei1999-laboratory", "mazzei1999-automotive")
# ---- the idealization: the machine every model of a comparison must share ------------------
# (docs/idealization.md). Declared once, in the case's optional [idealization] table; every
# model reads it from the case and implements each value or refuses it, naming itself and
# the field (ujoint.idealization).
#
# driver: how the driving shaft turns. "constant-speed": at Omega exactly (the paper).
DRIVERS = ("constant-speed",)
# load_law: the load torque T_L at the bearing end. "driving-torque": whatever keeps the
# driving torque at the constant T0 while the driver holds its speed (eq 18, the paper's:
# the load absorbs the driven shaft's spin inertia); "nominal-power": T0 / p2(Omega t) with
# the speed ratio of the undeflected joint; "constant": T0; "measured-power": T0 Omega /
# omega with omega the shaft's measured spin.
LOAD_LAWS = ("driving-torque", "nominal-power", "constant", "measured-power")
# load (direction of the load torque): along the shaft's deformed end tangent, along the
# fixed undeflected axis, or half-way (the mean moment of a second Hooke joint or a coupling,
# conservative): what defines each type (docs/torque.md) is the lateral part of the end
# torque as a multiple of the follower's ``T t_perp``
LOAD_TYPES = ("follower", "axial", "semitangential")
LOAD_TANGENT_SHARE = {"follower": 1.0, "semitangential": 0.5, "axial": 0.0}
# bearing: the law of the bearing's spring-dampers. "moving-axes": eqs 9-12, forces along the
# moving axes of the shaft's Euler angles; "fixed-axes": along the fixed lateral axes on the
# bearing end's displacement (a physical bearing). Both linearize to eq 21.
BEARING_LAWS = ("moving-axes", "fixed-axes")
# torsion of the driven shaft: "rigid" (the paper: torsion neglected) or "elastic" (GJ of the
# section, polar inertia along the shaft); it matters where a tilt of the shaft's root spins it
# (an angled joint) and the load does not absorb that spin (every law but driving-torque)
TORSIONS = ("rigid", "elastic")
# torque_form: the span torque of the flexible shaft, "consistent" (docs/torque.md) or
# "paper" (eqs 23-24 as printed, for the reproduction)
TORQUE_FORMS = ("consistent", "paper")
IDEALIZATION_FIELDS = {"driver": DRIVERS, "load_law": LOAD_LAWS, "load": LOAD_TYPES,
                       "bearing": BEARING_LAWS, "torsion": TORSIONS,
                       "torque_form": TORQUE_FORMS}
# a case that does not state a field gets (docs/idealization.md, "Defaults"): a driver held
# at speed, a load torque that does not follow the joint's 2 Omega fluctuation, leaving through
# a second joint or a coupling (semitangential), physical bearings, an elastic shaft
DEFAULT_IDEALIZATION = {"driver": "constant-speed", "load_law": "constant",
                        "load": "semitangential", "bearing": "fixed-axes",
                        "torsion": "elastic", "torque_form": "consistent"}
# the legacy [torque] table's keys and the fields they set

@dataclass(frozen=True)
class Case:
    """A validated case, SI units inside (angles in radians)."""

    name: str
    description: str
    length: float
    youngs_modulus: float
    density: float
    outer_radius: float
    inner_radius: float
    kx: float
    ky: float
    cx: float
    cy: float
    alpha0: float
    delta0: float
    nu_max: float
    gamma_max: float
    gamma_yield: float
    area_moment_given: float | None = None
    # the lowest operating speed ratio (None: the analyses choose, see comparisons.points)
    nu_min: float | None = None
    inertia_ratio_given: float | None = None
    poisson_ratio: float = 0.3
    material_damping_ratio: float = 0.0
    torque_form: str = DEFAULT_IDEALIZATION["torque_form"]
    load: str = DEFAULT_IDEALIZATION["load"]
    driver: str = DEFAULT_IDEALIZATION["driver"]
    load_law: str = DEFAULT_IDEALIZATION["load_law"]
    bearing_law: str = DEFAULT_IDEALIZATION["bearing"]
    torsion: str = DEFAULT_IDEALIZATION["torsion"]
    reference: str | None = None  # one of REFERENCES: this case is that machine of the paper
    source: str = field(default="<memory>", compare=False)

    # ---- geometry and inertia -------------------------------------------------------
    @property
    def area(self) -> float:
        return tube_area(self.outer_radius, self.inner_radius)

    @property
    def area_moment(self) -> float:
        if self.area_moment_given is not None:
            return self.area_moment_given
        return tube_area_moment(self.outer_radius, self.inner_radius)

    @property
    def bending_stiffness(self) -> float:
        """EI, N m^2."""
        return self.youngs_modulus * self.area_moment

    @property
    def mass_per_length(self) -> float:
        """rho A, kg/m."""
        return self.density * self.area

    @property
    def mass(self) -> float:
        return self.mass_per_length * self.length

    @property
    def J(self) -> float:
        """Transverse moment of inertia about the joint centre, m l^2 / 3 (kg m^2)."""
        return self.mass * self.length**2 / 3.0

    @property
    def eta(self) -> float:
        """Polar over transverse inertia, J_z / J."""
        if self.inertia_ratio_given is not None:
            return self.inertia_ratio_given
        return 1.5 * (self.outer_radius**2 + self.inner_radius**2) / self.length**2

    @property
    def Jz(self) -> float:
        return self.eta * self.J

    # ---- beam section (the multibody beam; the paper's models are torsionally rigid) -------
    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + poisson)), Pa; ``shaft.poisson_ratio`` defaults to 0.3 (steel)."""
        return shear_modulus_of(self.youngs_modulus, self.poisson_ratio)

    @property
    def shear_correction(self) -> float:
        """Timoshenko shear coefficient of a hollow circle (Cowper 1966, m = Ri / Ro):
        ``6 (1 + p) (1 + m^2)^2 / ((7 + 6 p) (1 + m^2)^2 + (20 + 12 p) m^2)``; a solid circle
        (m = 0) gives 6 (1 + p) / (7 + 6 p) = 0.886, a thin tube about 0.53."""
        p, m2 = self.poisson_ratio, (self.inner_radius / self.outer_radius) ** 2
        return 6.0 * (1.0 + p) * (1.0 + m2) ** 2 / ((7.0 + 6.0 * p) * (1.0 + m2) ** 2
                                                     + (20.0 + 12.0 * p) * m2)

    @property
    def radius_of_gyration(self) -> float:
        """sqrt(I / A) of the section, m."""
        return math.sqrt(self.area_moment / self.area)

    def shear_error(self, pair: int, rotary_inertia: bool = True) -> float:
        """Estimated relative error of the frequency of bending pair ``pair`` (1, 2, ...) of
        a beam without shear deformation against a Timoshenko beam: to first order in
        ``(r lambda)^2`` (r the radius of gyration), ``(r lambda)^2 E / (2 kappa G)``, plus
        ``(r lambda)^2 / 2`` without rotary inertia (Euler-Bernoulli); lambda =
        ``(pair + 1/4) pi / l``, the pinned-free wavenumber (an upper bound for a shaft on a
        bearing spring)."""
        lam = (pair + 0.25) * math.pi / self.length
        x = (self.radius_of_gyration * lam) ** 2
        shear = 0.5 * x * self.youngs_modulus / (self.shear_correction * self.shear_modulus)
        return shear + (0.0 if rotary_inertia else 0.5 * x)

    @property
    def torsional_stiffness(self) -> float:
        """GJ with the polar area moment 2 I, N m^2."""
        return self.shear_modulus * 2.0 * self.area_moment

    @property
    def polar_inertia_per_length(self) -> float:
        """Jz / l (kg m), so that a beam has the same polar inertia as the rigid shaft."""
        return self.Jz / self.length

    @property
    def kelvin_voigt_time(self) -> float:
        """Kelvin-Voigt retardation time mu (s) of the shaft material, stress
        ``E (eps + mu d eps/dt)``: ``shaft.material_damping_ratio`` is the damping ratio it
        gives the pinned-pinned bending mode at Omega0 (``mu = 2 zeta / Omega0``)."""
        return 2.0 * self.material_damping_ratio / self.omega0

    # ---- reference frequency and torque scale ----------------------------------------
    @property
    def omega0(self) -> float:
        """Omega0 = (pi/l)^2 sqrt(EI / rho A): first pinned-pinned bending frequency, rad/s."""
        return (math.pi / self.length) ** 2 * math.sqrt(self.bending_stiffness / self.mass_per_length)

    def rpm(self, nu):
        """Driving speed in rpm for the speed ratio nu = Omega / Omega0."""
        from .units import rpm

        return rpm(nu * self.omega0)

    def nu_from_rpm(self, rpm):
        return rpm * 2.0 * math.pi / 60.0 / self.omega0

    def torque(self, gamma):
        """Driving torque T0 (N m) for the torque group Gamma = T0 / (2 J Omega0^2)."""
        return 2.0 * self.J * self.omega0**2 * gamma

    def gamma_from_torque(self, torque):
        return torque / (2.0 * self.J * self.omega0**2)

    @property
    def force_scale(self) -> float:
        """J Omega0^2 / l (N): the force unit of the rigid problem (a spring force at unit
        angle is Kx~ of it); solver tolerances in newtons scale with it."""
        return self.J * self.omega0**2 / self.length

    # ---- rigid groups (eqs 19-21) ----------------------------------------------------
    @property
    def Kx_t(self) -> float:
        return self.length**2 * self.kx / (self.J * self.omega0**2)

    @property
    def Ky_t(self) -> float:
        return self.length**2 * self.ky / (self.J * self.omega0**2)

    @property
    def Cx_t(self) -> float:
        return self.length**2 * self.cx / (self.J * self.omega0)

    @property
    def Cy_t(self) -> float:
        return self.length**2 * self.cy / (self.J * self.omega0)

    # ---- flexible groups (eqs 29-31) -------------------------------------------------
    def gamma1(self, gamma):
        """Gamma1 = T0 / (rho A Omega0^2 l^3) for the torque group Gamma; equals 2 Gamma / 3."""
        return self.torque(gamma) / (self.mass_per_length * self.omega0**2 * self.length**3)

    @property
    def X2(self) -> float:
        """EI / (rho A Omega0^2 l^4); 1/pi^4 by the choice of Omega0."""
        return self.bending_stiffness / (self.mass_per_length * self.omega0**2 * self.length**4)

    @property
    def X4(self) -> float:
        """Gyroscopic group, polar inertia per length over rho A l^2: eta / 3."""
        return self.eta / 3.0

    @property
    def X3(self) -> float:
        """Rotary-inertia group, X4 / 2 (the paper's R^2 / 4 l^2 for a solid shaft)."""
        return self.X4 / 2.0

    @property
    def d1(self) -> float:
        return self.cx / (self.mass_per_length * self.omega0 * self.length)

    @property
    def d2(self) -> float:
        return self.cy / (self.mass_per_length * self.omega0 * self.length)

    @property
    def kx_beam(self) -> float:
        """K_x l^3 / EI, the spring group of eq 34."""
        return self.kx * self.length**3 / self.bending_stiffness

    @property
    def ky_beam(self) -> float:
        return self.ky * self.length**3 / self.bending_stiffness

    # ---- damping ratios ----------------------------------------------------------------
    @property
    def zeta_gamma(self) -> float:
        """Damping ratio of the gamma (y-spring) rigid mode at nu -> 0: C~y / (2 sqrt(K~y))."""
        return self.Cy_t / (2.0 * math.sqrt(self.Ky_t))

    @property
    def zeta_beta(self) -> float:
        """Damping ratio of the beta (x-spring) rigid mode at nu -> 0: C~x / (2 sqrt(K~x))."""
        return self.Cx_t / (2.0 * math.sqrt(self.Kx_t))

    def with_damping_ratio(self, zeta: float) -> "Case":
        """A copy whose bearing dampers give damping ratio ``zeta`` on both rigid modes."""
        if not (math.isfinite(zeta) and zeta >= 0):
            raise CaseError(f"damping ratio must be finite and >= 0, got {zeta!r}")
        scale = self.J * self.omega0 / self.length**2
        cx = 2.0 * zeta * math.sqrt(self.Kx_t) * scale
        cy = 2.0 * zeta * math.sqrt(self.Ky_t) * scale
        return self.replace(cx=cx, cy=cy)

    def replace(self, **changes) -> "Case":
        """A copy with some fields changed (SI units, angles in radians)."""
        from . import options

        options.check("Case.replace", changes, [f.name for f in dataclasses.fields(self)])
        return dataclasses.replace(self, **changes)

    @property
    def digest(self) -> str:
        """A hash of every parameter that changes a result (not the name, description or
        source): two cases with the same digest are the same machine, whatever their files."""
        import hashlib
        import json

        values = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)
                  if f.name not in ("name", "description", "source")}
        text = json.dumps(values, sort_keys=True, default=repr)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


    # ---- the idealization ---------------------------------------------------------------
    @property
    def idealization(self) -> "Idealization":
        """The machine's idealization (driver, load law and direction, bearing law, torsion,
        torque form, material damping): what every model of a comparison must share."""
        return Idealization(driver=self.driver, load_law=self.load_law, load=self.load,
                            bearing=self.bearing_law, torsion=self.torsion,
                            torque_form=self.torque_form,
                            material_damping_ratio=self.material_damping_ratio)

    def with_idealization(self, **changes) -> "Case":
        """A copy with idealization fields changed (names as in the [idealization] table:
        driver, load_law, load, bearing, torsion, torque_form, material_damping_ratio);
        an unknown field or value is an :class:`InputError` naming it."""
        out = {}
        for key, value in changes.items():
            if key == "material_damping_ratio":
                if not (isinstance(value, (int, float)) and math.isfinite(value) and value >= 0):
                    raise InputError(f"material_damping_ratio must be finite and >= 0, got "
                                     f"{value!r}")
                out[key] = float(value)
                continue
            if key not in IDEALIZATION_FIELDS:
                raise InputError(f"unknown idealization field {key!r}; choose from "
                                 f"{', '.join(IDEALIZATION_FIELDS)}, material_damping_ratio")
            if value not in IDEALIZATION_FIELDS[key]:
                raise InputError(f"idealization.{key} must be one of "
                                 f"{', '.join(IDEALIZATION_FIELDS[key])}, got {value!r}")
            out[_CASE_FIELD.get(key, key)] = value
        return self.replace(**out)

    def groups(self) -> dict[str, float]:
        """Every derived quantity, for reports and --json output."""
        return {
            "Omega0_rad_s": self.omega0,
            "mass_kg": self.mass,
            "J_kg_m2": self.J,
            "eta": self.eta,
            "area_moment_m4": self.area_moment,
            "Kx_t": self.Kx_t,
            "Ky_t": self.Ky_t,
            "Cx_t": self.Cx_t,
            "Cy_t": self.Cy_t,
            "X2": self.X2,
            "X3": self.X3,
            "X4": self.X4,
            "d1": self.d1,
            "d2": self.d2,
            "zeta_gamma": self.zeta_gamma,
            "zeta_beta": self.zeta_beta,
            "torque_per_gamma_N_m": self.torque(1.0),
            "gamma1_per_gamma": self.gamma1(1.0),
        }


# idealization field -> Case attribute (where the names differ)
_CASE_FIELD = {"bearing": "bearing_law"}


@dataclass(frozen=True)
class Idealization:
    """The idealized machine of a case (see :data:`IDEALIZATION_FIELDS`). Two models compare
    like with like only when they run the same one (:mod:`ujoint.idealization`)."""

    driver: str
    load_law: str
    load: str
    bearing: str
    torsion: str
    torque_form: str
    material_damping_ratio: float

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)

    def describe(self) -> str:
        """One line a report opens with."""
        zeta = self.material_damping_ratio
        return (f"driver {self.driver}; load law {self.load_law}, {self.load} load; "
                f"bearing {self.bearing}; torsion {self.torsion}; span torque "
                f"{self.torque_form}; material damping "
                + (f"{100 * zeta:g} %" if zeta else "none"))
