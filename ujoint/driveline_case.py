"""Driveline files: an ordered chain of joints and shafts (TOML), checked element by element.

A driveline file has ``[[joint]]`` and ``[[shaft]]`` arrays where a single-joint case has one
``[joint]`` table (so the two kinds cannot be confused, and every single-joint case file stays
what it was). Joint j connects shaft j - 1 (shaft 0 is the driver's) to
shaft j; there are as many shafts as joints, the last one the output::

    name = "propshaft-z"
    description = "..."
    [[joint]]            # angle_deg; plane_deg, phase_deg (default 0): ujoint.driveline
    angle_deg = 3.0
    [[shaft]]            # geometry and material as in a case file's [shaft]
    name = "tube"
    length = 1.4
    ...
    [[joint]]
    angle_deg = 3.0
    plane_deg = 180.0    # bent back: a Z arrangement
    [[shaft]]
    name = "pinion"
    support = "rigid"    # or a [shaft.bearing] table (kx, ky, cx, cy) like a case's
    ...
    [driver]             # optional: the source turns at the driving speed; an elastic
    stiffness = 2.0e4    # coupling (N m / rad, damping N m s / rad) to the first joint's
    inertia = 0.05       # input yoke of this inertia (kg m^2); without it the yoke turns
                         # with the source. kind = "torque": the source is an inertia
                         # (source_inertia, kg m^2) driven by the mean torque, its speed
                         # held by a constant-speed load
    [load]               # optional: "constant-speed" (a dynamometer; default) or "inertia"
    kind = "inertia"     # (kg m^2, on the last shaft's far end); torque: the mean torque the
    inertia = 2.0        # chain carries (N m, default 0); damping: viscous about the mean
    torque = 200.0       # speed (N m s / rad, default 0)
    [operating_range]
    rpm_max = 5000.0

A shaft between two joints is held by their crosses; a shaft with a joint at one end only
(the output) needs a bearing or a rigid support, else it would have a rigid-body lateral mode.
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .case import shear_modulus_of, tube_area, tube_area_moment
from .cases import (
    ALIASES,
    BUILTIN_DRIVELINES,
    PLAUSIBLE,
    _check_plausible,
    builtin_names,
    is_driveline_document,
    load_case,
    read_text,
    toml_document,
)
from .driveline import Chain, Joint
from .errors import CaseError, InputError
from .results import Result

SUPPORTS = ("joints", "rigid", "bearing")
_SHAFT = {"name": False, "length": True, "youngs_modulus": True, "density": True,
          "outer_radius": True, "inner_radius": True, "poisson_ratio": False,
          "support": False, "bearing": False}
_JOINT = {"angle_deg": True, "plane_deg": False, "phase_deg": False}
_BEARING = ("kx", "ky", "cx", "cy")
_DRIVER = ("kind", "stiffness", "damping", "inertia", "source_inertia")
DRIVER_KINDS = ("constant-speed", "torque")
LOAD_KINDS = ("constant-speed", "inertia")
_LOAD = ("kind", "inertia", "torque", "damping")


@dataclass(frozen=True)
class Driver:
    """The driver: a source turning at the constant driving speed (``kind``
    ``constant-speed``), or (``torque``) a source of inertia ``source_inertia`` (kg m^2: an
    engine's flywheel, a motor's rotor) driven by a constant torque, the mean torque the
    chain carries, whose speed the constant-speed load holds on average. ``stiffness``
    (N m / rad; None: rigid) and ``damping`` (N m s / rad) couple the source to the first
    joint's input yoke of ``inertia`` (kg m^2); with a rigid coupling the yoke turns with
    the source."""

    stiffness: float | None = None
    damping: float = 0.0
    inertia: float = 0.0
    kind: str = "constant-speed"
    source_inertia: float = 0.0

    @property
    def elastic(self) -> bool:
        return self.stiffness is not None

    @property
    def torque_driven(self) -> bool:
        return self.kind == "torque"


@dataclass(frozen=True)
class Load:
    """The load on the last shaft's far end: ``constant-speed`` (a dynamometer holding the
    driving speed) or ``inertia`` (kg m^2) with viscous ``damping`` about the mean speed
    (N m s / rad); ``torque``: the mean torque the chain carries to it (N m)."""

    kind: str = "constant-speed"
    inertia: float = 0.0
    torque: float = 0.0
    damping: float = 0.0


@dataclass(frozen=True)
class DrivelineShaft:
    """One shaft of the chain (SI), held by ``support``: "joints" (a cross at each end),
    "rigid" (its own stiff bearings) or "bearing" (springs ``bearing`` = kx, ky, cx, cy at its
    far end, as a single-joint case's)."""

    name: str
    length: float
    youngs_modulus: float
    density: float
    outer_radius: float
    inner_radius: float
    poisson_ratio: float
    support: str
    bearing: tuple | None = None

    @property
    def area(self) -> float:
        return tube_area(self.outer_radius, self.inner_radius)

    @property
    def area_moment(self) -> float:
        return tube_area_moment(self.outer_radius, self.inner_radius)

    @property
    def polar_inertia(self) -> float:
        """The shaft's polar moment of inertia about its axis, rho 2 I l (kg m^2)."""
        return self.density * 2.0 * self.area_moment * self.length

    @property
    def torsional_spring(self) -> float:
        """G J / l (N m / rad; a case's ``torsional_stiffness`` is G J, N m^2), J = 2 I the
        polar area moment of the tube."""
        g = shear_modulus_of(self.youngs_modulus, self.poisson_ratio)
        return g * 2.0 * self.area_moment / self.length

    @property
    def pinned_critical_rpm(self) -> float:
        """First bending critical speed of the shaft pinned at both ends (Euler-Bernoulli,
        (pi / l)^2 sqrt(EI / rho A), no gyroscopic shift), rpm: where the crosses hold an
        intermediate shaft."""
        w = (math.pi / self.length) ** 2 * math.sqrt(
            self.youngs_modulus * self.area_moment / (self.density * self.area))
        return w * 60.0 / (2.0 * math.pi)


@dataclass(frozen=True)
class DrivelineIdealization:
    """The machine's laws as the results record them (a single-joint case's
    ``idealization``): the driver's coupling and the load."""

    driver: Driver
    load: Load

    def as_dict(self) -> dict:
        d, lo = self.driver, self.load
        return {"driver": d.kind + (", elastic coupling" if d.elastic else ""),
                "load": lo.kind}

    def describe(self) -> str:
        d, lo = self.driver, self.load
        src = (f"torque-driven source of {d.source_inertia:g} kg m^2" if d.torque_driven
               else "driver at constant speed")
        drv = (f"{src} on a coupling of {d.stiffness:g} N m/rad (yoke {d.inertia:g} kg m^2)"
               if d.elastic else src)
        load = ("a constant-speed load" if lo.kind == "constant-speed"
                else f"a load of {lo.inertia:g} kg m^2")
        return f"{drv}, {load} taking {lo.torque:g} N m"


@dataclass(frozen=True)
class Driveline:
    """A driveline file: its joints (:class:`ujoint.driveline.Joint`) and shafts, in order
    from the driver, and the largest driver speed (rpm)."""

    name: str
    description: str
    joints: tuple
    shafts: tuple
    rpm_max: float
    source: str
    driver: Driver = Driver()
    load: Load = Load()

    def chain(self) -> Chain:
        return Chain(self.joints, source=self.source)

    @property
    def bending_shafts(self) -> tuple:
        """The chain indices (shaft j follows joint j) of the shafts held by a cross at each
        end (``support = "joints"``): the ones that bend between the joints."""
        return tuple(i for i, s in enumerate(self.shafts, start=1) if s.support == "joints")

    @property
    def digest(self) -> str:
        """Digest of every parameter (not the name or the source): two drivelines with the
        same digest are the same machine."""
        import hashlib

        text = repr((self.joints, self.shafts, self.driver, self.load, self.rpm_max))
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    # ---- the groups of the reduced models (the single-joint case's, of one shaft) -------
    @property
    def reference_shaft(self) -> int:
        """Index of the shaft whose groups scale the reduced models: the first one the
        crosses hold (an intermediate shaft), else the first."""
        return next((i for i, s in enumerate(self.shafts) if s.support == "joints"), 0)

    @property
    def omega0(self) -> float:
        """Omega0 (rad/s): the reference shaft's first bending frequency pinned at both ends,
        as a single-joint case's; the speed ratio is nu = Omega / Omega0."""
        return self.shafts[self.reference_shaft].pinned_critical_rpm * 2.0 * math.pi / 60.0

    @property
    def J(self) -> float:
        """The reference shaft's transverse inertia about its end, m l^2 / 3 (kg m^2), as a
        single-joint case's: the inertia unit of the reduced models."""
        s = self.shafts[self.reference_shaft]
        return s.density * s.area * s.length ** 3 / 3.0

    def rpm(self, nu):
        from .units import rpm

        return rpm(nu * self.omega0)

    def nu_from_rpm(self, rpm):
        return rpm * 2.0 * math.pi / 60.0 / self.omega0

    @property
    def nu_max(self) -> float:
        return self.nu_from_rpm(self.rpm_max)

    def torque(self, gamma):
        """The mean torque (N m) of the torque group Gamma = T0 / (2 J Omega0^2)."""
        return 2.0 * self.J * self.omega0 ** 2 * gamma

    def gamma_from_torque(self, torque):
        return torque / (2.0 * self.J * self.omega0 ** 2)

    @property
    def idealization(self) -> "DrivelineIdealization":
        return DrivelineIdealization(self.driver, self.load)

    @property
    def gamma_max(self) -> float:
        """The torque group of the load's mean torque (the operating torque)."""
        return self.gamma_from_torque(abs(self.load.torque))


def driveline_names() -> list[str]:
    return sorted(BUILTIN_DRIVELINES)


def load_driveline(spec: str | Path) -> Driveline:
    """A built-in driveline (:data:`BUILTIN_DRIVELINES`) or a driveline file."""
    return parse_driveline(*read_text(str(spec), BUILTIN_DRIVELINES, "driveline"))


def parse_driveline(text: str, source: str = "<string>") -> Driveline:
    """Parse and check a driveline document; every error names ``source`` and the element
    (``joint 2``, ``shaft 1 ('tube')``) and its field."""
    doc = toml_document(text, source)

    def fail(where: str, why: str):
        raise CaseError(f"{source}: {where}: {why}")

    for key in doc:
        if key not in ("name", "description", "joint", "shaft", "driver", "load",
                       "operating_range"):
            fail(f"field '{key}'", "unknown key")
    for key in ("name", "description"):
        if not isinstance(doc.get(key), str) or not doc[key].strip():
            fail(f"field '{key}'", "missing or not a non-empty string")
    joints_doc, shafts_doc = doc.get("joint"), doc.get("shaft", [])
    if not isinstance(joints_doc, list) or not joints_doc:
        fail("field 'joint'", "a driveline needs an array of [[joint]] tables")
    if not isinstance(shafts_doc, list):
        fail("field 'shaft'", "must be an array of [[shaft]] tables")
    if len(shafts_doc) != len(joints_doc):
        n, m = len(joints_doc), len(shafts_doc)
        fail("the chain does not close",
             f"{n} joints and {m} shafts: joint {m + 1} has no shaft after it" if m < n else
             f"{n} joints and {m} shafts: shaft {n + 1} has no joint before it")
    joints = tuple(_joint(j, i, fail) for i, j in enumerate(joints_doc, start=1))
    shafts = tuple(_shaft(s, i, i == len(shafts_doc), fail)
                   for i, s in enumerate(shafts_doc, start=1))
    rng = doc.get("operating_range")
    if not isinstance(rng, dict) or "rpm_max" not in rng:
        fail("field 'operating_range.rpm_max'", "missing")
    for key in rng:
        if key != "rpm_max":
            fail(f"field 'operating_range.{key}'", "unknown key")
    rpm = _number(rng["rpm_max"], "field 'operating_range.rpm_max'", fail)
    if rpm <= 0:
        fail("field 'operating_range.rpm_max'", f"must be > 0, got {rpm!r}")
    out = Driveline(doc["name"], doc["description"], joints, shafts, rpm, source,
                    _driver(doc.get("driver", {}), fail), _load(doc.get("load", {}), fail))
    if out.driver.torque_driven and out.load.kind != "constant-speed":
        fail("field 'driver.kind'", "a torque-driven source needs a load that holds the speed "
             "(load kind = \"constant-speed\"): with an inertia load nothing would fix the "
             "chain's angle and mean speed (a rigid-body mode)")
    try:
        out.chain()  # the joints' angle limits, named by joint
    except InputError as exc:
        raise CaseError(str(exc)) from None
    return out


def _number(v, where, fail) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        fail(where, f"must be a finite number, got {v!r}")
    return float(v)


def _table(t, where, keys, fail) -> dict:
    if not isinstance(t, dict):
        fail(f"field '{where}'", "must be a table")
    for key in t:
        if key not in keys:
            fail(f"field '{where}.{key}'", "unknown key")
    return t


def _non_negative(t, where, key, fail) -> float:
    v = _number(t.get(key, 0.0), f"field '{where}.{key}'", fail)
    if v < 0:
        fail(f"field '{where}.{key}'", f"must be >= 0, got {v!r}")
    return v


def _driver(t, fail) -> Driver:
    t = _table(t, "driver", _DRIVER, fail)
    kind = t.get("kind", "constant-speed")
    if kind not in DRIVER_KINDS:
        fail("field 'driver.kind'", f"must be one of {', '.join(DRIVER_KINDS)}, got {kind!r}")
    damping, inertia, source = (_non_negative(t, "driver", k, fail)
                                for k in ("damping", "inertia", "source_inertia"))
    if kind == "torque" and source <= 0:
        fail("field 'driver.source_inertia'", "must be > 0 for a torque-driven source (kind = "
             "\"torque\": a torque on no inertia has no equation of motion)")
    if kind == "constant-speed" and "source_inertia" in t:
        fail("field 'driver.source_inertia'", "a source at constant speed has no inertia "
             "that matters: give kind = \"torque\"")
    if "stiffness" not in t:
        if inertia or damping:
            fail("field 'driver.stiffness'", "missing: without an elastic coupling the first "
                 "joint's input yoke turns with the source, so its inertia and damping do "
                 "nothing")
        return Driver(kind=kind, source_inertia=source)
    k = _number(t["stiffness"], "field 'driver.stiffness'", fail)
    if k <= 0:
        fail("field 'driver.stiffness'", f"must be > 0, got {k!r}")
    if inertia <= 0:
        fail("field 'driver.inertia'", "must be > 0 with an elastic coupling (the input "
             "yoke's inertia; a massless yoke on a spring has no equation of motion)")
    return Driver(k, damping, inertia, kind, source)


def _load(t, fail) -> Load:
    t = _table(t, "load", _LOAD, fail)
    kind = t.get("kind", "constant-speed")
    if kind not in LOAD_KINDS:
        fail("field 'load.kind'", f"must be one of {', '.join(LOAD_KINDS)}, got {kind!r}")
    torque = _number(t.get("torque", 0.0), "field 'load.torque'", fail)
    damping, inertia = (_non_negative(t, "load", k, fail) for k in ("damping", "inertia"))
    if kind == "inertia" and inertia <= 0:
        fail("field 'load.inertia'", "must be > 0 for a load of kind \"inertia\"")
    if kind == "constant-speed" and (inertia or damping):
        fail("field 'load.kind'", "a constant-speed load (a dynamometer) has no inertia or "
             "damping of its own: give kind = \"inertia\"")
    return Load(kind, inertia, torque, damping)


def _joint(t, i, fail) -> Joint:
    if not isinstance(t, dict):
        fail(f"joint {i}", "must be a table")
    for key in t:
        if key not in _JOINT:
            fail(f"joint {i}", f"unknown key '{key}'")
    if "angle_deg" not in t:
        fail(f"joint {i}", "field 'angle_deg' missing")
    vals = {k: _number(t.get(k, 0.0), f"joint {i}: field '{k}'", fail) for k in _JOINT}
    return Joint.from_degrees(vals["angle_deg"], vals["plane_deg"], vals["phase_deg"])


def _shaft(t, i, last, fail) -> DrivelineShaft:
    if not isinstance(t, dict):
        fail(f"shaft {i}", "must be a table")
    label = f"shaft {i}" + (f" ('{t['name']}')" if isinstance(t.get("name"), str) else "")
    for key in t:
        if key not in _SHAFT:
            fail(label, f"unknown key '{key}'")
    for key, required in _SHAFT.items():
        if required and key not in t:
            fail(label, f"field '{key}' missing")
    v = {k: _number(t[k], f"{label}: field '{k}'", fail)
         for k in ("length", "youngs_modulus", "density", "outer_radius", "inner_radius")}
    for k in ("length", "youngs_modulus", "density", "outer_radius"):
        if v[k] <= 0:
            fail(f"{label}: field '{k}'", f"must be > 0, got {v[k]!r}")
        if f"shaft.{k}" in PLAUSIBLE:
            _check_plausible(f"shaft.{k}", v[k], lambda _, why: fail(f"{label}: field '{k}'", why))
    if not 0.0 <= v["inner_radius"] < v["outer_radius"]:
        fail(f"{label}: field 'inner_radius'", "must lie in [0, outer_radius)")
    nu = _number(t.get("poisson_ratio", 0.3), f"{label}: field 'poisson_ratio'", fail)
    if not 0.0 <= nu < 0.5:
        fail(f"{label}: field 'poisson_ratio'", f"must lie in [0, 0.5), got {nu!r}")
    bearing = None
    if "bearing" in t:
        b = t["bearing"]
        if not isinstance(b, dict) or set(b) != set(_BEARING):
            fail(f"{label}: field 'bearing'", "must be a table of exactly kx, ky, cx, cy")
        bearing = tuple(_number(b[k], f"{label}: field 'bearing.{k}'", fail) for k in _BEARING)
        if min(bearing[:2]) <= 0 or min(bearing[2:]) < 0:
            fail(f"{label}: field 'bearing'", "kx, ky must be > 0 and cx, cy >= 0")
    support = t.get("support", "bearing" if bearing else ("joints" if not last else None))
    if support not in SUPPORTS:
        if last and support is None:
            fail(label, "has a joint at one end only and neither a bearing nor support = "
                 "\"rigid\": it would have a rigid-body lateral mode")
        fail(f"{label}: field 'support'", f"must be one of {', '.join(SUPPORTS)}, got {support!r}")
    if support == "joints" and last:
        fail(label, "has a joint at one end only, so the crosses cannot hold it: give it a "
             "bearing or support = \"rigid\" (else a rigid-body lateral mode)")
    if support == "bearing" and bearing is None:
        fail(f"{label}: field 'bearing'", "missing (support = \"bearing\")")
    return DrivelineShaft(t.get("name", f"shaft {i}"), v["length"], v["youngs_modulus"],
                          v["density"], v["outer_radius"], v["inner_radius"], nu, support,
                          bearing)


def load_machine(spec: str | Path):
    """What ``spec`` names, as itself: a :class:`Driveline` (a built-in driveline or a file
    with ``[[joint]]`` tables) or a single-joint :class:`ujoint.case.Case` (``ujoint
    validate`` derives its checks from which it is); an unknown name is one line listing
    both kinds."""
    s = str(spec)
    if s in BUILTIN_DRIVELINES:
        return load_driveline(s)
    path = Path(s)
    if path.is_file():
        try:
            text = path.read_text()
            doc = tomllib.loads(text)
        except (OSError, UnicodeDecodeError, tomllib.TOMLDecodeError):
            doc = {}  # load_case names what is wrong with it
        if is_driveline_document(doc):
            return parse_driveline(text, source=str(path))
    elif s not in builtin_names() and s not in ALIASES:
        raise CaseError(f"'{s}': not a built-in driveline ({', '.join(driveline_names())}) or "
                        f"case ({', '.join(builtin_names())}) and no such file")
    return load_case(spec)


def load_any(spec: str | Path) -> Driveline:
    """A driveline by name or file, or a single-joint case (built-in or file) as the
    driveline of its one joint (:meth:`ujoint.driveline.Joint.from_paper`) and its shaft on
    its bearing, up to the case's largest speed."""
    c = load_machine(spec)
    if isinstance(c, Driveline):
        return c
    shaft = DrivelineShaft(c.name, c.length, c.youngs_modulus, c.density, c.outer_radius,
                           c.inner_radius, c.poisson_ratio, "bearing", (c.kx, c.ky, c.cx, c.cy))
    return Driveline(c.name, c.description, (Joint.from_paper(c.alpha0, c.delta0),), (shaft,),
                     float(c.rpm(c.nu_max)), c.source)


@dataclass
class KinematicsResult(Result):
    """Every shaft's exact speed ratio over one driver turn (``tau``, rad; ``speed`` rows:
    the driver, then shaft 1 to n), each shaft's range (``shafts``: name, support, least
    and largest ratio, fluctuation, the first bending critical pinned at the crosses where
    the crosses hold it), and the output's residual (fluctuation, equivalent residual angle
    exact and by the second-order sum, deg)."""

    name: str
    joints_deg: list
    rpm_max: float
    tau: np.ndarray
    speed: np.ndarray
    shafts: list
    residual: dict

    def _view(self):
        return {"name": self.name, "joints_deg": self.joints_deg, "rpm_max": self.rpm_max,
                "shafts": self.shafts, "residual": self.residual}

    def plot(self, ax=None):
        from .plotting import _axes

        ax = _axes(ax, figsize=(7.0, 3.8))
        deg = np.degrees(self.tau)
        for i, row in enumerate(self.shafts, start=1):
            last = i == len(self.shafts)
            ax.plot(deg, self.speed[i], lw=2.0 if last else 1.2, ls="-" if last else "--",
                    label=f"shaft {i} {row['name']}" + (" (output)" if last else "")
                    + f": {row['min']:.6f} .. {row['max']:.6f}")
        ax.axhline(1.0, color="0.5", lw=0.6)
        r = self.residual
        ax.set_title(f"{self.name}: speed ratios over one driver turn\noutput's equivalent "
                     f"residual angle {_angle_text(r)}", fontsize=8)
        ax.set_xlabel("driver angle (deg)")
        ax.set_ylabel("speed ratio omega / Omega")
        ax.set_xlim(0.0, 360.0)
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
        return ax


# below this the output's fluctuation is round-off (a constant-velocity chain's is 1e-15)
ROUND_OFF = 1e-13


def _angle_text(r) -> str:
    if r["fluctuation"] < ROUND_OFF:
        return "0 deg (constant velocity to round-off)"
    return f"{r['equivalent_angle_deg']:.4f} deg (second-order sum {r['second_order_deg']:.4f})"


def kinematics(d: Driveline, samples: int = 721) -> KinematicsResult:
    """The driveline's exact kinematics over one driver turn (:class:`KinematicsResult`)."""
    chain = d.chain()
    tau = np.linspace(0.0, 2.0 * math.pi, samples)
    k = chain.kinematics(tau)
    rows = []
    for i, s in enumerate(d.shafts, start=1):
        f = chain.fluctuation(shaft=i)
        rows.append({"name": s.name, "support": s.support, "min": f["min"], "max": f["max"],
                     "fluctuation": f["fluctuation"],
                     "pinned_critical_rpm": (s.pinned_critical_rpm if s.support == "joints"
                                             else None)})
    out = f  # the last shaft is the output
    residual = {"fluctuation": out["fluctuation"],
                "equivalent_angle_deg": out["equivalent_angle_deg"],
                "second_order_deg": chain.second_order_residual_angle()}
    joints = [[math.degrees(j.angle), math.degrees(j.plane), math.degrees(j.phase)]
              for j in d.joints]
    return KinematicsResult(d.name, joints, d.rpm_max, tau, k.speed, rows, residual)


def describe(res: KinematicsResult) -> list[str]:
    """The command line's lines for a :class:`KinematicsResult`."""
    js = "; ".join(f"{a:g} deg in plane {p:g} deg, phase {ph:g} deg" for a, p, ph in res.joints_deg)
    lines = [f"{res.name}: {len(res.joints_deg)} joint(s) ({js}), up to {res.rpm_max:.0f} rpm"]
    for i, r in enumerate(res.shafts, start=1):
        extra = ""
        if r["pinned_critical_rpm"] is not None:
            c = r["pinned_critical_rpm"]
            where = "inside" if c / 2 <= res.rpm_max else "above"
            extra = (f"; held by the crosses: first bending critical {c:.0f} rpm (pinned, "
                     f"Euler-Bernoulli), the joints' 2x meets it at {c / 2:.0f} rpm ({where} "
                     "the operating range)")
        lines.append(f"  shaft {i} {r['name']:<10} speed ratio {r['min']:.6f} .. {r['max']:.6f}, "
                     f"fluctuation {r['fluctuation']:.3e} ({r['support']}){extra}")
    r = res.residual
    lines.append(f"  output: fluctuation {r['fluctuation']:.3e}, equivalent residual angle "
                 f"{_angle_text(r)}")
    return lines
