"""The paper's facts: numbers printed in Mazzei, Argento & Scott (1999) and its zone names.

Only values printed in the paper's text are here; its figures' curves are not transcribed.
They apply only to a case that declares it is one of the paper's machines
(``reference = "mazzei1999-laboratory"`` or ``"mazzei1999-automotive"`` in its TOML;
:func:`machine`); a case's ``name`` never decides it. Models and analyses know nothing of
this module: the Roman-numeral zone names are put on their results here.
"""

from ujoint.cases import Case

ROMAN = {1: "I", 2: "II", 3: "III", 4: "IV", 5: "V", 6: "VI", 7: "VII", 8: "VIII", 9: "IX",
         10: "X", 11: "XI"}

def machine(case: Case) -> str | None:
    """``"laboratory"`` or ``"automotive"`` for a case that declares it is that machine of the
    paper, else None."""
    ref = getattr(case, "reference", None)
    return ref.split("-", 1)[1] if ref and ref.startswith("mazzei1999-") else None


def zone_name(machine_name: str | None, kind: str, modes, order: int):
    """The paper's Roman numeral for a zone (kind, modes, order of
    ``reduced_models.stability.label_interval``) of one of its machines, or None."""
    if machine_name not in ("laboratory", "automotive"):
        return None
    if kind == "flutter":
        return "XI" if machine_name == "automotive" else None
    if order != 1:
        return None
    table = {
        ("principal", (1,)): 1, ("principal", (2,)): 2, ("sum", (1, 2)): 3,
        ("difference", (1, 2)): 4,
    }
    # Rigid-flexible combinations come in close pairs (nu3 ~ nu4); the paper names a pair
    # once. Laboratory: V, VI difference with nu2, nu1 (the lower two in nu), VII, VIII sum
    # with nu1, nu2; IX, X principal of nu3, nu4. Automotive: V (nu3+nu1)/2, VI (nu4+nu2)/2.
    if machine_name == "laboratory":
        table.update({("difference", (2, 3)): 5, ("difference", (2, 4)): 5,
                      ("difference", (1, 3)): 6, ("difference", (1, 4)): 6,
                      ("sum", (1, 3)): 7, ("sum", (1, 4)): 7,
                      ("sum", (2, 3)): 8, ("sum", (2, 4)): 8,
                      ("principal", (3,)): 9, ("principal", (4,)): 10})
    else:
        table.update({("sum", (1, 3)): 5, ("sum", (1, 4)): 5, ("sum", (2, 3)): 6,
                      ("sum", (2, 4)): 6})
    n = table.get((kind, tuple(modes)))
    return ROMAN[n] if n else None


def interval_name(case: Case, info: dict):
    """The paper's name of one classified interval (a ``zones`` interval or a chart label's
    zone), overlapping zones joined (``IX+X``); None for a case that is not the paper's."""
    m = machine(case)
    name = zone_name(m, info["kind"], tuple(info["modes"]), info["order"])
    names = {zone_name(m, k, tuple(md), o) for k, md, o in info.get("coincident", [])} - {None}
    if len(names) > 1:
        name = "+".join(sorted(names, key=list(ROMAN.values()).index))
    return name


def name_zones(case: Case, intervals: list) -> list:
    """``zones`` intervals with ``paper_name`` (None where the case or the zone has none) and
    the name put before the label."""
    out = []
    for iv in intervals:
        name = interval_name(case, iv)
        out.append(iv.replace(paper_name=name,
                              label=f"{name}: {iv.label}" if name else iv.label))
    return out


def name_zone_rows(case: Case, rows: list) -> list:
    """:func:`name_zones` of zone rows held as dicts (a Campbell diagram's), as dicts."""
    from ujoint.rows import ZoneInterval

    return [iv.as_dict() for iv in name_zones(case, [ZoneInterval.from_mapping(r, f"zones[{i}]")
                                                     for i, r in enumerate(rows)])]


def name_chart(case: Case, ch):
    """The chart with its labels prefixed by the paper's zone names (in place; returned)."""
    ch.labels = [(f"{n}: {text}" if (n := interval_name(case, info)) else text, nu, g)
                 if info else (text, nu, g)
                 for (text, nu, g), info in zip(ch.labels, ch.label_zones)]
    return ch


NATURAL_FREQUENCIES = {  # section 6: nu_n1, nu_n2 (predominantly rigid), nu_n3, nu_n4
    "laboratory": (0.067, 0.121, 1.564, 1.569),
    "automotive": (0.036, 0.074, 1.563, 1.565),
}

# Section 7, Fig 15: laboratory, Gamma = 0.0002, nu = 0.067, non-linear rigid model.
FIG15 = {"nu": 0.067, "gamma": 0.0002, "amplitude_deg": 43.0}

# Section 8, Figs 16-18: laboratory, Gamma = 0.0002, zero initial conditions.
FORCED = {
    "gamma": 0.0002,
    "nu_candidate": 0.0605,  # = nu_n2 / 2 with the paper's nu_n2 = 0.121 (eq 41)
    "nu_off": 0.04,
    "nonlinear_steady_deg": 28.0,
    "midspan_flexible_mm": 0.70,
    "midspan_rigid_mm": 0.23,
    "midspan_static_mm": 0.53,
    "nu_flexible_candidate": 0.7815,  # = 1.5630 / 2
}

# Section 6: the torque at which the paper reports its zone widths, by machine.
SECTION6_GAMMA = {"laboratory": 0.0008, "automotive": 0.0002}

# Section 6: zone widths in rpm.
LAB_WIDTHS_0_0008 = {"IV": 47.0, "I": 18.0, "III": 54.0, "II": 11.0}
AUTO_WIDTHS_0_0002 = {"I": 101.0, "III": 76.0, "II": 25.0}

# Section 6, Fig 14: the automotive shaft with ten times the bearing damping, Cx = Cy = 5.0
# N s/m ("zeta_1 = 0.07 and zeta_2 = 0.03"); "instability zones only occur for values of torque
# that are larger than the shaft static yielding torque (Gamma = 0.0005)": zones I and III
FIG14 = {"cx": 5.0, "cy": 5.0, "zeta": (0.07, 0.03), "zones": ("I", "III"), "gamma": 0.0005}
