"""Case files: the TOML schema, its checks (unit slips, plausibility, the idealization
table), and the built-in cases. A case file becomes a :class:`ujoint.case.Case` (the
parameters and derived groups, re-exported here with the limits every analysis checks).
"""

from __future__ import annotations

import math
import tomllib
import warnings
from importlib import resources
from pathlib import Path

from .case import (  # noqa: F401  (the public names of a case, re-exported)
    _CASE_FIELD,
    BEARING_LAWS,
    DEFAULT_IDEALIZATION,
    DRIVERS,
    GAMMA_LIMIT,
    GREENHILL_GAMMA,
    IDEALIZATION_FIELDS,
    JOINT_LIMIT_DEG,
    LOAD_LAWS,
    LOAD_TANGENT_SHARE,
    LOAD_TYPES,
    NU_CASE_LIMIT,
    NU_MAX,
    NU_MIN,
    REFERENCES,
    TORQUE_FORMS,
    TORSIONS,
    Case,
    Idealization,
    check_nu,
    gamma_problem,
    joint_angle_ok,
    nu_problem,
)
from .errors import CaseError, CaseWarning

BUILTIN = {"lab": "lab.toml", "automotive": "automotive.toml"}
# the built-in driveline files (ujoint.driveline_case reads them)
BUILTIN_DRIVELINES = {"propshaft-z": "propshaft-z.toml", "propshaft-w": "propshaft-w.toml",
                      "propshaft-phase-error": "propshaft-phase-error.toml"}
DRIVELINE_NOT_YET = ("a driveline (an array of [[joint]] tables): the single-joint models do "
                     "not take one; `ujoint kinematics` and the driveline models (--model "
                     "driveline-torsion, driveline-torsion-exact, exudyn-driveline-torsion) "
                     "do (docs/drivelines.md)")
# the names the cases give themselves (every output prints these) are accepted too
ALIASES = {"laboratory": "lab"}

# section -> {key: required?}
_SCHEMA: dict[str, dict[str, bool]] = {
    "shaft": {
        "length": True,
        "youngs_modulus": True,
        "density": True,
        "outer_radius": True,
        "inner_radius": True,
        "area_moment": False,
        "inertia_ratio": False,
        "poisson_ratio": False,
        "material_damping_ratio": False,
    },
    "bearing": {"kx": True, "ky": True, "cx": True, "cy": True},
    "joint": {"alpha0_deg": True, "delta0_deg": True},
    "operating_range": {"nu_min": False, "nu_max": True, "gamma_max": True,
                        "gamma_yield": True, "beyond_yield": False},
}
# true / false keys (the rest are numbers)
_BOOLEAN = {"operating_range.beyond_yield"}
_TOP = ("name", "description")
_LEGACY_TORQUE_KEYS = {"form": "torque_form", "load": "load"}

_POSITIVE = {
    "shaft.length",
    "shaft.youngs_modulus",
    "shaft.density",
    "shaft.outer_radius",
    "shaft.area_moment",
    "shaft.inertia_ratio",
    "operating_range.nu_min",
    "operating_range.nu_max",
    "operating_range.gamma_max",
    "operating_range.gamma_yield",
}
_NON_NEGATIVE = {"shaft.inner_radius", "shaft.material_damping_ratio", "bearing.kx", "bearing.ky", "bearing.cx", "bearing.cy"}

# Plausible ranges (SI) that catch unit slips before any work: field -> (low, high, unit,
# [(factor, unit the slip was probably in), ...]). A length of 1e-5 m makes the derived
# groups overflow (Omega0 ~ 1/l^2); 207 "Pa" is 207 GPa; 7.83 "kg/m^3" is g/cm^3.
# Bounds: 1 mm .. 1 km for a shaft; E from stiff polymers (1e8 Pa) past diamond (1.2e12);
# density from foams (100 kg/m^3) past osmium (22 600).
PLAUSIBLE = {
    "shaft.length": (1e-3, 1e3, "m", "lengths are in metres (460 mm is 0.46)",
                     [(1e-3, "mm"), (1e-2, "cm")]),
    "shaft.youngs_modulus": (1e8, 1e13, "Pa", "the unit is Pa, not GPa (207 GPa is 2.07e11)",
                             [(1e9, "GPa"), (1e6, "MPa")]),
    "shaft.density": (100.0, 30000.0, "kg/m^3", "the unit is kg/m^3, not g/cm^3 (7.83 g/cm^3 "
                      "is 7830)", [(1e3, "g/cm^3")]),
}  # field -> (low, high, unit, the rule with an example, [(factor, slipped unit), ...])
# A stated area_moment or inertia_ratio may differ from its geometric value (the paper's
# laboratory values are 3 % off, on purpose: docs/errata.md): beyond CONSISTENCY it is
# worth a warning, beyond a factor SLIP_FACTOR it is a unit slip (mm^4 for m^4 is 1e12).
CONSISTENCY = 0.05
SLIP_FACTOR = 10.0
# outer_radius >= length * MAX_RADIUS_PER_LENGTH is a disc, not a shaft: radius in mm typed
# as m. A length over MAX_SLENDERNESS outer radii is a wire: length in mm typed as m.
MAX_RADIUS_PER_LENGTH = 0.5
MAX_SLENDERNESS = 1e4


def builtin_names() -> list[str]:
    return sorted(BUILTIN)


def load_case(spec: str | Path) -> Case:
    """Load a case from a built-in name (``lab``, ``automotive``) or a TOML path."""
    spec_s = ALIASES.get(str(spec), str(spec))
    if spec_s in BUILTIN_DRIVELINES:
        raise CaseError(f"case '{spec_s}': {DRIVELINE_NOT_YET}")
    return parse_case(*read_text(spec_s, BUILTIN, "case"))


def read_text(spec: str, builtin: dict, kind: str) -> tuple[str, str]:
    """(text, source) of a built-in file of ``builtin`` (name -> file in ``ujoint.data``) or
    of the file at ``spec``; a ``kind`` ("case", "driveline") names it in errors."""
    if spec in builtin:
        return (resources.files("ujoint.data").joinpath(builtin[spec]).read_text(),
                f"built-in {kind} '{spec}'")
    path = Path(spec)
    if not path.is_file():
        raise CaseError(f"{kind} '{spec}': not a built-in {kind} ({', '.join(sorted(builtin))}) "
                        "and no such file")
    try:
        return path.read_text(), str(path)
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError(f"{path}: cannot read {kind} file: {exc}") from None


def is_driveline_document(doc: dict) -> bool:
    """A TOML document with an array of ``[[joint]]`` tables (a case file has one table)."""
    return isinstance(doc.get("joint"), list)


def toml_document(text: str, source: str) -> dict:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise CaseError(f"{source}: malformed TOML: {exc}") from None


def parse_case(text: str, source: str = "<string>") -> Case:
    """Parse and validate TOML text; every error names ``source`` and the field.

    Beyond types and signs, unit slips are caught before any work (:data:`PLAUSIBLE`,
    :func:`_check_proportions`, :func:`_check_stated`): they are errors when the value
    cannot be meant, and a :class:`CaseWarning` when a stated value merely disagrees with
    the geometry."""
    doc = toml_document(text, source)

    def fail(fieldname: str, why: str):
        raise CaseError(f"{source}: field '{fieldname}': {why}")

    if is_driveline_document(doc):
        raise CaseError(f"{source}: {DRIVELINE_NOT_YET}")
    for key in doc:
        if key not in _TOP and key not in _SCHEMA and key not in ("torque", "reference",
                                                                   "idealization"):
            fail(key, "unknown key")
    ideal = _parse_idealization(doc, fail)
    for key in _TOP:
        if key not in doc:
            fail(key, "missing")
        if not isinstance(doc[key], str):
            fail(key, "must be a string")
    if not doc["name"].strip():
        fail("name", "must not be empty (every report and figure is named by it)")
    reference = doc.get("reference")
    if reference is not None and reference not in REFERENCES:
        fail("reference", f"must be one of {', '.join(REFERENCES)} (or absent for a case that "
             f"is not one of the paper's machines), got {reference!r}")

    values: dict[str, float] = {}
    for section, keys in _SCHEMA.items():
        table = doc.get(section)
        if table is None:
            fail(section, "missing section")
        if not isinstance(table, dict):
            fail(section, "must be a table")
        for key in table:
            if key not in keys:
                fail(f"{section}.{key}", "unknown key")
        for key, required in keys.items():
            dotted = f"{section}.{key}"
            if key not in table:
                if required:
                    fail(dotted, "missing")
                continue
            value = table[key]
            if dotted in _BOOLEAN:
                if not isinstance(value, bool):
                    fail(dotted, f"must be true or false, got {value!r}")
                values[dotted] = value
                continue
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                fail(dotted, f"must be a number, got {value!r}")
            value = float(value)
            if not math.isfinite(value):
                fail(dotted, f"must be finite, got {value!r}")
            if dotted in _POSITIVE and value <= 0:
                fail(dotted, f"must be > 0, got {value!r}")
            if dotted in _NON_NEGATIVE and value < 0:
                fail(dotted, f"must be >= 0, got {value!r}")
            if dotted in PLAUSIBLE:
                _check_plausible(dotted, value, fail)
            values[dotted] = value

    if not 0.0 <= values.get("shaft.poisson_ratio", 0.3) < 0.5:
        fail("shaft.poisson_ratio", f"must lie in [0, 0.5), got {values['shaft.poisson_ratio']!r}")
    if values["shaft.inner_radius"] >= values["shaft.outer_radius"]:
        fail("shaft.inner_radius", "must be smaller than shaft.outer_radius")
    _check_proportions(values, fail)
    stated_warnings = _check_stated(values, fail)
    for dotted in ("joint.alpha0_deg", "joint.delta0_deg"):
        if not joint_angle_ok(values[dotted]):
            fail(dotted, f"must lie in (-{JOINT_LIMIT_DEG:g}, {JOINT_LIMIT_DEG:g}) degrees, got "
                         f"{values[dotted]!r}")
    for dotted in ("bearing.kx", "bearing.ky"):
        if values[dotted] == 0:
            # A free end has a zero-frequency rigid mode that the eq 32-34 functions miss.
            fail(dotted, "must be > 0 (the shaft must rest on the bearing spring)")

    case = Case(
        name=doc["name"],
        description=doc["description"],
        length=values["shaft.length"],
        youngs_modulus=values["shaft.youngs_modulus"],
        density=values["shaft.density"],
        outer_radius=values["shaft.outer_radius"],
        inner_radius=values["shaft.inner_radius"],
        area_moment_given=values.get("shaft.area_moment"),
        inertia_ratio_given=values.get("shaft.inertia_ratio"),
        poisson_ratio=values.get("shaft.poisson_ratio", 0.3),
        material_damping_ratio=values.get("shaft.material_damping_ratio", 0.0),
        torque_form=ideal["torque_form"],
        load=ideal["load"],
        driver=ideal["driver"],
        load_law=ideal["load_law"],
        bearing_law=ideal["bearing"],
        torsion=ideal["torsion"],
        reference=reference,
        kx=values["bearing.kx"],
        ky=values["bearing.ky"],
        cx=values["bearing.cx"],
        cy=values["bearing.cy"],
        alpha0=math.radians(values["joint.alpha0_deg"]),
        delta0=math.radians(values["joint.delta0_deg"]),
        nu_max=values["operating_range.nu_max"],
        nu_min=values.get("operating_range.nu_min"),
        gamma_max=values["operating_range.gamma_max"],
        gamma_yield=values["operating_range.gamma_yield"],
        source=source,
    )
    _check_groups(case, source)
    _check_operating_range(case, values, fail)
    stated_warnings += _check_bearing_modes(case)
    # warnings last: a case that is refused gets its one error line, nothing more
    for fieldname, why in stated_warnings:
        warnings.warn(f"{source}: field '{fieldname}': {why}", CaseWarning, stacklevel=2)
    return case


def _parse_idealization(doc, fail) -> dict:
    """The idealization fields of a case document: the [idealization] table, the legacy
    [torque] table (form, load) for what it sets, :data:`DEFAULT_IDEALIZATION` for the rest.
    A field set in both tables is refused (one source of truth)."""
    out = dict(DEFAULT_IDEALIZATION)
    seen = {}
    for table, names in (("idealization", {k: k for k in IDEALIZATION_FIELDS}),
                         ("torque", _LEGACY_TORQUE_KEYS)):
        t = doc.get(table, {})
        if not isinstance(t, dict):
            fail(table, "must be a table")
        for key, value in t.items():
            if key not in names:
                fail(f"{table}.{key}", "unknown key; choose from " + ", ".join(names))
            name = names[key]
            choices = IDEALIZATION_FIELDS[name]
            if value not in choices:
                fail(f"{table}.{key}", f"must be one of {', '.join(choices)}, got {value!r}")
            if name in seen:
                fail(f"{table}.{key}", f"is also set by {seen[name]}: state it once, in "
                     "[idealization]")
            seen[name] = f"{table}.{key}"
            out[name] = value
    if out["torque_form"] == "paper" and out["load"] != "follower":
        fail("idealization.torque_form", "'paper' (eqs 23-24 as printed) is the paper's "
             f"follower-load model only, not load {out['load']!r}")
    return out


def _check_plausible(dotted, value, fail):
    """Refuse a value outside :data:`PLAUSIBLE`, naming the unit and, when a common
    slip (GPa for Pa, mm for m, g/cm^3 for kg/m^3) lands in range, what was meant."""
    lo, hi, unit, rule, slips = PLAUSIBLE[dotted]
    if lo <= value <= hi:
        return
    for factor, other in slips:
        if lo <= value * factor <= hi:  # name the likely slip instead of the example
            rule = f"{rule.split(' (')[0]}: if {value:g} is in {other}, write {value * factor:.6g}"
            break
    fail(dotted, f"{value:g} {unit} is outside the plausible range {lo:g} .. {hi:g} {unit}; "
                 f"{rule}")


def _check_proportions(values, fail):
    """A shaft is long and thin: refuse a radius of half the length or more (radius in mm
    typed as metres) and a length of more than MAX_SLENDERNESS radii (length in mm)."""
    length, ro = values["shaft.length"], values["shaft.outer_radius"]
    if ro >= MAX_RADIUS_PER_LENGTH * length:
        hint = (f"; if {ro:g} is in mm, write {ro * 1e-3:.6g}"
                if ro * 1e-3 < MAX_RADIUS_PER_LENGTH * length else "")
        fail("shaft.outer_radius", f"{ro:g} m is not less than half of shaft.length "
             f"({length:g} m): that is a disc, not a shaft (radii are in metres){hint}")
    if length > MAX_SLENDERNESS * ro:
        hint = (f"; if {length:g} is in mm, write {length * 1e-3:.6g}"
                if length * 1e-3 >= PLAUSIBLE["shaft.length"][0] else "")
        fail("shaft.length", f"{length:g} m is more than {MAX_SLENDERNESS:g} times "
             f"shaft.outer_radius ({ro:g} m): that is a wire, not a shaft (lengths are in "
             f"metres){hint}")


def _geometric(values):
    """The geometric area moment pi/4 (Ro^4 - Ri^4) and inertia ratio
    3 (Ro^2 + Ri^2) / (2 l^2) of the case's radii (what Case uses when none is stated)."""
    ro, ri, length = (values[f"shaft.{k}"] for k in ("outer_radius", "inner_radius", "length"))
    return {"shaft.area_moment": (math.pi / 4.0 * (ro**4 - ri**4), "m^4",
                                  "pi/4 (Ro^4 - Ri^4)",
                                  "area_moment is in m^4 (1 mm^4 is 1e-12 m^4)"),
            "shaft.inertia_ratio": (1.5 * (ro**2 + ri**2) / length**2, "",
                                    "3 (Ro^2 + Ri^2) / (2 l^2)",
                                    "inertia_ratio is Jz / J, dimensionless")}


def _check_stated(values, fail):
    """Compare a stated area_moment / inertia_ratio with the radii: off by more than a
    factor SLIP_FACTOR is refused (a unit slip), by more than CONSISTENCY it is returned as
    a warning (field, why) for the caller to issue once the case is known to be valid."""
    found = []
    for dotted, (geo, unit, formula, rule) in _geometric(values).items():
        if dotted not in values:
            continue
        ratio = values[dotted] / geo
        said = f"{values[dotted]:.4g}{' ' + unit if unit else ''}"
        if not 1.0 / SLIP_FACTOR <= ratio <= SLIP_FACTOR:
            fail(dotted, f"{said} is {ratio:.3g} times the {formula} = {geo:.4g} of the "
                 f"radii: a unit slip? {rule}")
        if abs(ratio - 1.0) > CONSISTENCY:
            found.append((dotted, f"{said} differs by {100 * (ratio - 1):+.1f} % from "
                          f"{formula} = {geo:.4g} of the radii (more than "
                          f"{100 * CONSISTENCY:g} %); the stated value is used"))
    return found


def _check_operating_range(case: Case, values, fail):
    """The operating range in the paper's groups: a speed ratio that looks like rpm, a torque
    group that looks like N m, a range past yield that does not say it means it."""
    why = nu_problem(case, case.nu_max)
    if why:
        fail("operating_range.nu_max", why)
    if case.nu_min is not None and not case.nu_min < case.nu_max:
        fail("operating_range.nu_min", f"{case.nu_min:g} must be below nu_max = {case.nu_max:g}")
    for dotted in ("operating_range.gamma_max", "operating_range.gamma_yield"):
        why = gamma_problem(case, values[dotted])
        if why:
            fail(dotted, why)
    if case.gamma_max > case.gamma_yield and not values.get("operating_range.beyond_yield"):
        fail("operating_range.gamma_max",
             f"{case.gamma_max:g} ({case.torque(case.gamma_max):.3g} N m) is above gamma_yield = "
             f"{case.gamma_yield:g} ({case.torque(case.gamma_yield):.3g} N m): the shaft would "
             "yield inside its own operating range; state beyond_yield = true in "
             "[operating_range] to chart past yield on purpose")


# a rigid bearing mode at or above critical damping does not oscillate: it has no natural
# frequency, no parametric zone and no resonance (every analysis that names modes lacks it)
OVERDAMPED = 1.0


def _check_bearing_modes(case: Case):
    """Warnings (field, why) for a rigid bearing mode that is overdamped."""
    found = []
    for plane, zeta, k, c in (("x", case.zeta_beta, "bearing.kx", "bearing.cx"),
                              ("y", case.zeta_gamma, "bearing.ky", "bearing.cy")):
        if zeta >= OVERDAMPED:
            found.append((c, f"the {plane}-plane bearing mode is overdamped (damping ratio "
                             f"{zeta:.3g} >= 1 with {k} = {getattr(case, k.split('.')[1]):g} N/m): "
                             "it does not oscillate, so it has no natural frequency, parametric "
                             "zone or resonance, and the analyses report the other modes only"))
    return found


def _check_groups(case: Case, source: str):
    """Last line of defence: every derived group finite, so that no analysis starts from
    (or overflows on) a case whose numbers are out of floating-point range."""
    try:
        groups = case.groups()
    except (OverflowError, ZeroDivisionError, ValueError) as exc:
        raise CaseError(f"{source}: the derived groups cannot be computed ({exc}); check the "
                        f"units of the [shaft] and [bearing] fields (SI)") from None
    bad = [k for k, v in groups.items() if not math.isfinite(v)]
    if bad:
        raise CaseError(f"{source}: derived group '{bad[0]}' is {groups[bad[0]]!r}; check the "
                        f"units of the [shaft] and [bearing] fields (SI)")
