"""Design answers for a case: margins from its operating range to every zone, the least
change of one design variable that clears the range, the rules of thumb beside the Floquet
answer, and (for the paper's automotive shaft) the damping of Fig 14.

The operating range is the box of speeds :func:`comparisons.points.operating_speeds` and
torques 0 to ``gamma_max``, held fixed in rpm and N m while a design variable changes. It
is **clear** when no point of it is unstable: the *box excess* (:func:`box_excess`), the
largest ``rho - 1 - tol`` of the spectral radius over the box, is <= 0. The excess is taken
on a grid (:data:`N_NU` speeds spaced geometrically, at :data:`ROWS` of gamma_max) with every
row's largest local maxima refined by two zooming scans in nu (:func:`_zoom`), and at
gamma_max a window of +-3 % around every first-order emanation point in the range (and the
principal ones of order 2), scanned at 61 speeds and zoomed, so that a tongue narrower than
the grid is still found. A tongue of higher order narrower than the grid's spacing can still
hide between two speeds. The tests check that 0.95 of a least damping leaves a zone open in
the range, and that the flexible laboratory shaft's narrow zones IX and X are found.

A **least change** (:func:`least_change`) moves one variable from the case's value in the
direction that helps (damping up, joint angle down; stiffness both ways, the smaller change
kept) in steps of a factor :data:`STEP` until the box excess changes sign, then finds the
root by Brent's method on the logarithm of the variable (``xtol`` :data:`XTOL`): the value
is the root of the spectral radius, not a grid point.

A zone's **onset torque** (:func:`onset_gamma`) is the tip of its tongue: the least gamma at
which the peak spectral radius over the zone's speeds reaches 1 + tol, by Brent's method on
gamma. Its torque margin is (onset - gamma_max) / gamma_max; its speed margin the gap between
the zone at gamma_max and the range, in % of the nearer range edge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq

from comparisons import paper, points
from comparisons.rules import rules
from reduced_models.frequencies import natural_frequencies
from reduced_models.stability import emanation_points, floquet, point_tolerance, zones
from ujoint import models
from ujoint.cases import Case
from ujoint.errors import InputError, SolverError
from ujoint.results import Result

N_NU = 241
ROWS = (0.5, 1.0)  # the box's torques searched, as shares of gamma_max (zones widen with it)
CANDIDATES = 3  # local maxima refined per row
TONGUE_WINDOW, TONGUE_SCAN = 0.03, 61  # each emanation point's window (+-3 %) and first scan
ZOOM = 11  # speeds per refining scan
PEAK_SCAN = 41  # speeds of a tongue's first scan (onset_gamma)
STEP = 2.0  # the bracketing factor of a design variable
XTOL = 1e-3  # Brent's tolerance on log(value): 0.1 %
# the torques (shares of gamma_max) at which tongues are looked for: low enough to see them
# apart, up to above the range (those closed at gamma_max too); over the operating speeds
# widened by WINDOW each way, SCAN speeds each
LEVELS = (1 / 16, 1 / 4, 1 / 2, 1.0, 1.5)
WINDOW = 1.5
SCAN = 2001
FLUTTER_SPEEDS, FLUTTER_TOP = 25, 100.0  # the flutter boundary's speeds and torque reach


# ---- the box and the zones -----------------------------------------------------------------
def with_hill(analysis, *args, **kwargs):
    """``analysis(*args, **kwargs)`` by the default Floquet engine; where that engine
    refuses the batch (its Liouville check at a point), by Hill's method, the independent
    engine, instead (``method="hill"``)."""
    try:
        return analysis(*args, **kwargs)
    except SolverError:
        return analysis(*args, **kwargs, method="hill")


def _rho(model, nu, gamma):
    """Spectral radii at the points (nu, gamma) (broadcast) and each point's unstable
    tolerance (:func:`reduced_models.stability.point_tolerance`; :func:`with_hill`)."""
    r = with_hill(floquet, model, np.atleast_1d(nu), gamma)
    return r.spectral_radius, point_tolerance(r)


def _zoom(model, windows, gammas, n: int = ZOOM, rounds: int = 2, first: int | None = None):
    """The largest rho - 1 - tol in each window [a, b] at its gamma, and where: ``rounds``
    scans of ``n`` speeds (the first of ``first``, default ``n``), each over the two spacings
    around the last one's best point (all windows in one Floquet batch per round)."""
    windows = np.array(windows, dtype=float).reshape(-1, 2)
    gammas = np.broadcast_to(np.asarray(gammas, dtype=float), (len(windows),))
    best = np.full(len(windows), -np.inf)
    where = windows[:, 0].copy()
    for r in range(rounds):
        m = first if (r == 0 and first) else n
        grid = windows[:, :1] + np.linspace(0.0, 1.0, m)[None] * (windows[:, 1:] - windows[:, :1])
        rho, tol = _rho(model, grid.ravel(), np.repeat(gammas, m))
        ex_all = (rho - 1 - tol).reshape(grid.shape)
        i = np.argmax(ex_all, axis=1)
        k = np.arange(len(windows))
        ex = ex_all[k, i]
        better = ex > best
        best[better], where[better] = ex[better], grid[k, i][better]
        lo, hi = grid[k, np.maximum(i - 1, 0)], grid[k, np.minimum(i + 1, m - 1)]
        windows = np.stack([lo, hi], axis=1)
    return best, where


def _peak(model, lo: float, hi: float, gamma: float) -> tuple[float, float]:
    """(largest rho - 1 - tol, its speed) over [lo, hi] at gamma (:func:`_zoom`, three rounds
    from a scan of PEAK_SCAN speeds)."""
    nus = np.linspace(lo, hi, PEAK_SCAN)
    rho, tol = _rho(model, nus, gamma)
    e = rho - 1 - tol
    i = int(np.argmax(e))
    ex, x = _zoom(model, [(nus[max(i - 1, 0)], nus[min(i + 1, PEAK_SCAN - 1)])], gamma)
    return (float(ex[0]), float(x[0])) if ex[0] > e[i] else (float(e[i]), float(nus[i]))


def _tongue_centres(model, lo: float, hi: float) -> list[float]:
    """The emanation points (eqs 39-40, at-rest frequencies) of the principal zones of order
    1 and 2 and of the combination zones of order 1 that lie in [lo, hi]."""
    nu_n = natural_frequencies(model).nu_n
    return sorted({float(c) for c, kind, _, order in emanation_points(nu_n, max_order=2)
                   if lo <= c <= hi and (order == 1 or kind == "principal")})


def box_excess(model, nu_lo: float, nu_hi: float, gamma_max: float, n_nu: int = N_NU) -> dict:
    """The largest ``rho - 1 - tol`` over the box (module docstring): ``{"excess", "nu",
    "gamma"}``; <= 0 means the box is clear."""
    nus = np.geomspace(nu_lo, nu_hi, n_nu)
    gs = np.array(ROWS) * gamma_max
    rho, tol = _rho(model, np.tile(nus, len(gs)), np.repeat(gs, n_nu))
    grid = (rho - 1 - tol).reshape(len(gs), n_nu)  # each point's excess
    windows, rows = [], []
    for r, g in enumerate(gs):
        x = grid[r]
        inner = np.nonzero((x[1:-1] >= x[:-2]) & (x[1:-1] >= x[2:]))[0] + 1
        for i in sorted(set(inner.tolist()) | {0, n_nu - 1}, key=lambda i: -x[i])[:CANDIDATES]:
            windows.append((nus[max(i - 1, 0)], nus[min(i + 1, n_nu - 1)]))
            rows.append(g)
    # the tongues of the first-order emanation points (principal ones to order 2) inside the
    # range, at gamma_max, each in a window of its own: a tongue narrower than the grid's
    # spacing (the laboratory's flexible zones IX and X near nu = 1.56) is found there
    for c in _tongue_centres(model, nu_lo, nu_hi):
        windows.append((c * (1 - TONGUE_WINDOW), c * (1 + TONGUE_WINDOW)))
        rows.append(gs[-1])
    ex, where = _zoom(model, windows, rows, first=TONGUE_SCAN)
    k = int(np.argmax(ex))
    r, j = np.unravel_index(np.argmax(grid), grid.shape)
    if grid[r, j] > ex[k]:
        return {"excess": float(grid[r, j]), "nu": float(nus[j]), "gamma": float(gs[r])}
    return {"excess": float(ex[k]), "nu": float(where[k]), "gamma": float(rows[k])}


def onset_gamma(model, lo: float, hi: float, below: float, above: float) -> float:
    """The tip of a tongue open at ``above`` over [lo, hi] and not seen at ``below``: the
    least gamma at which its peak spectral radius reaches 1 + tol (Brent's method on gamma;
    from 0 where it is open at ``below`` already, 0.0 where it is open at zero torque;
    ``above`` itself where it is not open there)."""
    def h(g):
        return _peak(model, lo, hi, g)[0]

    if h(above) <= 0:
        return float(above)
    a = below
    if a > 0 and h(a) > 0:
        a = 0.0
    if a == 0.0 and h(0.0) > 0:
        return 0.0
    return float(brentq(h, a, above, xtol=1e-4 * above))


def _model(case, name, options):
    return models.make(name, case, **options)


def frozen(case: Case) -> Case:
    """The case with its operating speeds' lower end stated (``nu_min``), so that a design
    change that moves the natural frequencies does not move the range with them."""
    if case.nu_min is not None:
        return case
    return case.replace(nu_min=points.operating_speeds(case)[0])


def _speed_margin(lo_z, hi_z, lo, hi) -> float | None:
    """Gap between a zone [lo_z, hi_z] and the range [lo, hi], % of the nearer range edge;
    None where they overlap."""
    if hi_z < lo:
        return 100.0 * (lo - hi_z) / lo
    if lo_z > hi:
        return 100.0 * (lo_z - hi) / hi
    return None


def tongues(case: Case, model) -> tuple[list, list]:
    """The tongues over the widened operating speeds: the zones at every torque of
    :data:`LEVELS` (shares of gamma_max, ascending); a tongue is an interval that holds no
    lower level's tongue, labelled where it first appears (zones merge as the torque grows).
    ``(tongues, levels)``: each tongue ``{"first": ZoneInterval, "level": index}``, and
    every level's intervals."""
    lo, hi = points.operating_speeds(case)
    found, levels = [], []
    for li, share in enumerate(LEVELS):
        ivs = paper.name_zones(case, with_hill(zones, model, share * case.gamma_max,
                                               lo / WINDOW, hi * WINDOW, n_scan=SCAN).intervals)
        levels.append(ivs)
        for iv in ivs:
            if not any(iv.contains(t["first"].centre) for t in found):
                found.append({"first": iv, "level": li})
    return found, levels


def margins(case: Case, model_name: str, options: dict | None = None) -> list[dict]:
    """One row per tongue (:func:`tongues`): its label (the paper's numeral too where the
    case is the paper's), kind and modes, the zone that holds it at gamma_max (merged with
    its neighbours there, if they are), its onset torque (:func:`onset_gamma`), the speed
    margin (None where it overlaps the range) and the torque margin (%), and its ``status``:
    ``unstable in the range``, ``clear by speed`` or ``clear by torque``."""
    model = _model(case, model_name, options or {})
    lo, hi = points.operating_speeds(case)
    gmax = case.gamma_max
    found, levels = tongues(case, model)
    at_max = levels[LEVELS.index(1.0)]
    rows = []
    for t in found:
        iv, li = t["first"], t["level"]
        below = LEVELS[li - 1] * gmax if li else 0.0
        onset = onset_gamma(model, iv.nu_lo, iv.nu_hi, below, LEVELS[li] * gmax)
        z = next((z for z in at_max if z.contains(iv.centre)), None)
        span = (z.nu_lo, z.nu_hi) if z is not None else (iv.nu_lo, iv.nu_hi)
        speed = _speed_margin(*span, lo, hi)
        # the onset decides at the range's speeds: a tongue open at gamma_max may be too
        # narrow there for the scan to hold its first-seen centre
        status = ("clear by speed" if speed is not None else
                  "unstable in the range" if (z is not None or onset <= gmax) else
                  "clear by torque")
        rows.append({"label": iv.label, "kind": iv.kind, "modes": list(iv.modes or ()),
                     "order": iv.order, "paper_name": iv.paper_name,
                     "first_seen": {"gamma": LEVELS[li] * gmax, "nu": [iv.nu_lo, iv.nu_hi]},
                     "at_gamma_max": None if z is None else {"label": z.label,
                                                             "nu": [z.nu_lo, z.nu_hi]},
                     "onset_gamma": onset, "onset_torque": case.torque(onset),
                     "torque_margin_pct": 100.0 * (onset - gmax) / gmax,
                     "speed_margin_pct": speed, "status": status})
    rows.append(flutter_row(case, model))
    return rows


def flutter_row(case: Case, model) -> dict:
    """The flutter boundary of eqs 35-37 (the constant-coefficient part) over the operating
    speeds (:data:`FLUTTER_SPEEDS` of them, geometric), as a margins row: its least onset
    torque up to FLUTTER_TOP * gamma_max, where, and the torque margin (inf: none there)."""
    from reduced_models.flutter import flutter_gamma

    lo, hi = points.operating_speeds(case)
    gmax = case.gamma_max
    nus = np.geomspace(lo, hi, FLUTTER_SPEEDS)
    g = np.array([flutter_gamma(model, float(x), gamma_max=FLUTTER_TOP * gmax, n_scan=81)
                  for x in nus])
    i = int(np.argmin(g))
    onset = float(g[i])
    finite = np.isfinite(onset)
    return {"label": "flutter (eqs 35-37)", "kind": "flutter boundary", "modes": [],
            "order": 0, "paper_name": None,
            "first_seen": {"gamma": onset if finite else None, "nu": [float(nus[i])] * 2},
            "at_gamma_max": None, "onset_gamma": onset,
            "onset_torque": case.torque(onset) if finite else float("inf"),
            "torque_margin_pct": 100.0 * (onset - gmax) / gmax if finite else float("inf"),
            "speed_margin_pct": None,
            "status": "unstable in the range" if onset <= gmax else "clear by torque"}


def remaining(rows: list[dict]) -> dict:
    """The least margins a margins table leaves: in torque over the tongues that reach the
    range's speeds, in speed over those outside them (None where there are none)."""
    torque = [r for r in rows if r["speed_margin_pct"] is None]
    speed = [r for r in rows if r["speed_margin_pct"] is not None]
    t = min(torque, key=lambda r: r["torque_margin_pct"], default=None)
    v = min(speed, key=lambda r: r["speed_margin_pct"], default=None)
    return {"torque_margin_pct": None if t is None else t["torque_margin_pct"],
            "torque_zone": None if t is None else t["label"],
            "speed_margin_pct": None if v is None else v["speed_margin_pct"],
            "speed_zone": None if v is None else v["label"]}


# ---- the design variables -----------------------------------------------------------------
@dataclass(frozen=True)
class Change:
    """One design variable: the case fields it scales together (``absolute``: the value
    itself, from ``start`` where the case has 0), the direction that helps (+1 up, -1 down,
    0 both), the factor's limits and the case field a model must read for it to matter."""

    name: str
    text: str
    fields: tuple
    direction: int
    limit: float  # the largest factor (or value, if absolute) tried
    unit: str
    absolute: bool = False
    start: float = 0.0
    needs: str | None = None

    def value(self, case: Case) -> float:
        return float(getattr(case, self.fields[0]))

    def apply(self, case: Case, x: float) -> Case:
        """The case with this variable at x (a factor on the case's values, or the value)."""
        if self.absolute:
            return case.replace(**{f: float(x) for f in self.fields})
        return case.replace(**{f: float(getattr(case, f)) * x for f in self.fields})

    def describe(self, case: Case, x: float) -> str:
        if self.absolute:
            return f"{self.fields[0]} = {x:.4g}"
        vals = ", ".join(f"{f} = {_show(f, getattr(case, f) * x)}" for f in self.fields)
        return f"{vals} (x {x:.4g})"


def _show(fieldname, v):
    return f"{math.degrees(v):.4g} deg" if fieldname in ("alpha0", "delta0") else f"{v:.4g}"


CHANGES = {c.name: c for c in (
    Change("bearing-damping", "bearing damping cx, cy together", ("cx", "cy"), +1, 1000.0, "N s/m"),
    Change("cx", "bearing damping cx alone", ("cx",), +1, 1000.0, "N s/m"),
    Change("cy", "bearing damping cy alone", ("cy",), +1, 1000.0, "N s/m"),
    Change("material-damping", "shaft material damping ratio", ("material_damping_ratio",), +1,
           0.5, "", absolute=True, start=1e-4, needs="material_damping_ratio"),
    Change("bearing-stiffness", "bearing stiffness kx, ky together", ("kx", "ky"), 0, 100.0, "N/m"),
    Change("joint-angle", "joint angles alpha0, delta0 together", ("alpha0", "delta0"), -1,
           100.0, "deg"),
)}


def check_changes(names) -> list:
    """``names`` as a list, each one of :data:`CHANGES` (else an InputError naming it)."""
    for c in names:
        if c not in CHANGES:
            raise InputError(f"unknown design change {c!r}; choose from {', '.join(CHANGES)}")
    return list(names)


def least_change(case: Case, change: str, model_name: str | None = None,
                 options: dict | None = None, at_case: dict | None = None) -> dict:
    """The least change of ``change`` (a :data:`CHANGES` name) that clears the operating
    range (module docstring). ``{"change", "status", "x" (factor or value; None where not
    cleared), "describe", "excess_at_case", "evaluations"}``; status ``cleared``, ``clear
    already``, ``not cleared`` (within the variable's limit) or ``not applicable`` (the model
    does not read the field). ``at_case``: the case's :func:`box_excess`, where the caller
    has it."""
    ch = CHANGES[check_changes([change])[0]]
    name = model_name or points.reference_model(case).name
    options = options or {}
    case = frozen(case)
    out = {"change": ch.name, "text": ch.text, "model": name}
    if ch.needs and ch.needs not in models.get(name).reads:
        return {**out, "status": "not applicable", "x": None,
                "describe": f"{name} does not read {ch.needs}"}
    lo, hi = points.operating_speeds(case)
    count = [0]

    def excess_at(x):
        count[0] += 1
        e = box_excess(_model(ch.apply(case, x), name, options), lo, hi, case.gamma_max)
        out["excess_at_last"] = e["excess"]  # where a search that does not clear ends
        return e

    x0 = ch.value(case) if ch.absolute else 1.0
    e0 = at_case or box_excess(_model(case, name, options), lo, hi, case.gamma_max)
    out["excess_at_case"] = e0["excess"]
    if e0["excess"] <= 0:
        return {**out, "status": "clear already", "x": x0, "describe": ch.describe(case, x0),
                "evaluations": count[0]}
    found, ends = [], []  # ends: each direction's limit and its box excess, where not cleared
    for d in ((+1, -1) if ch.direction == 0 else (ch.direction,)):
        n_found = len(found)
        prev = x0 if not (ch.absolute and x0 == 0) else None
        x = x0 if prev is not None else ch.start / STEP
        while True:
            x = x * STEP ** d
            if (ch.absolute and x > ch.limit) or (not ch.absolute and
                                                   (x > ch.limit or x < 1 / ch.limit)):
                break
            try:
                clear_here = excess_at(x)["excess"] <= 0
            except SolverError as exc:  # the engine fails past here: the search stops
                out.setdefault("stopped", []).append(f"at {ch.describe(case, x)}: {exc}")
                break
            if clear_here:
                if prev is None:  # cleared at the first value tried from zero
                    found.append(x)
                    break
                t = brentq(lambda t: excess_at(math.exp(t))["excess"], math.log(prev),
                           math.log(x), xtol=XTOL)
                # the root's clear side: the value returned clears the range
                x_star = math.exp(t)
                if excess_at(x_star)["excess"] > 0:
                    x_star = math.exp(t + d * XTOL)
                found.append(x_star)
                break
            prev = x
        if len(found) == n_found:
            ends.append(f"within {ch.describe(case, ch.limit if d > 0 else 1 / ch.limit)}, box "
                        f"excess there {out.get('excess_at_last', float('nan')):+.3g}")
    if not found:
        reach = (f"the engine failed {out['stopped'][-1]}" if out.get("stopped") else
                 " nor ".join(ends))
        return {**out, "status": "not cleared", "x": None, "evaluations": count[0],
                "describe": f"not cleared {reach}"}
    x = min(found, key=lambda v: abs(math.log(v / x0)) if x0 > 0 else v)
    return {**out, "status": "cleared", "x": x, "describe": ch.describe(case, x),
            "evaluations": count[0]}


# ---- the paper's Fig 14 ---------------------------------------------------------------------
def fig14(case: Case, model_name: str, options: dict | None = None) -> dict | None:
    """For the paper's automotive shaft: the bearing damping cx = cy at which each of the
    zones the paper names (I and III) starts above the yield torque, and the onset of each at
    the paper's 5 N s/m; None for any other case."""
    if paper.machine(case) != "automotive":
        return None
    options = options or {}
    case = frozen(case)
    f = paper.FIG14
    g_y = f["gamma"]

    # each zone's window: where it is open at the top level at the paper's damping (the
    # damping narrows a tongue but hardly moves it)
    strong = case.replace(cx=f["cx"], cy=f["cy"], gamma_max=g_y)
    _, levels = tongues(strong, _model(strong, model_name, options))
    windows = {iv.paper_name: (iv.nu_lo, iv.nu_hi) for iv in levels[-1]}
    top = LEVELS[-1] * g_y

    def onset_at(c, numeral):
        if numeral not in windows:
            raise SolverError(f"fig14: zone {numeral} is not open at Gamma = {top:g} with the "
                              f"paper's damping")
        m = _model(case.replace(cx=c, cy=c), model_name, options)
        return onset_gamma(m, *windows[numeral], 0.0, top)

    out = {"paper_damping": f["cx"], "paper_zeta": list(f["zeta"]), "gamma_yield": g_y,
           "model": model_name, "zones": {}}
    out["zeta_at_paper_damping"] = [strong.zeta_beta, strong.zeta_gamma]
    for numeral in f["zones"]:
        g5 = onset_at(f["cx"], numeral)
        c_lo, c_hi = f["cx"], f["cx"]
        while onset_at(c_hi, numeral) < g_y:
            c_lo, c_hi = c_hi, c_hi * STEP
            if c_hi > 1000 * f["cx"]:
                raise SolverError(f"fig14: zone {numeral} does not leave yield by cx = {c_hi:g}")
        c_star = (brentq(lambda c: onset_at(c, numeral) - g_y, c_lo, c_hi, xtol=1e-3 * c_lo)
                  if c_hi > c_lo else c_lo)
        z = case.replace(cx=c_star, cy=c_star)
        out["zones"][numeral] = {"onset_at_paper_damping": g5, "least_damping": c_star,
                                 "zeta_at_least": [z.zeta_beta, z.zeta_gamma]}
    return out


def missing_zones(case: Case, model_name: str, options: dict | None = None) -> list[str]:
    """Notes on zones the design model lacks: a model without bending modes (the rigid one)
    where the operating speeds reach the lowest first-order emanation point (eqs 39-40) of a
    bending mode of the flexible model (three terms per plane)."""
    from reduced_models.flexible import FlexibleLinear
    from reduced_models.frequencies import lateral_pairs, modes_at_rest

    model = _model(case, model_name, options or {})
    if model.n_dof > 2:
        return []
    flex = FlexibleLinear(case, 3)
    rest = modes_at_rest(flex)
    pair = lateral_pairs(flex, rest)
    cands = []
    for nu, kind, modes, _ in emanation_points(rest[0], max_order=1):
        pairs = [pair[m - 1] for m in modes]
        # a bending mode's zone; not the difference of one pair's two planes (the same
        # bending shape)
        if max(pairs) <= 0 or (len(pairs) == 2 and pairs[0] == pairs[1]):
            continue
        text = (f"nu{modes[0]}" if kind == "principal" else
                f"(nu{modes[0]}+nu{modes[1]})/2" if kind == "sum" else
                f"(nu{modes[1]}-nu{modes[0]})/2")
        cands.append((nu, text))
    lo, hi = points.operating_speeds(case)
    inside = [c for c in cands if lo <= c[0] <= hi]
    if not inside:
        return []
    low, text = min(inside)
    return [f"The operating speeds reach nu = {low:.4g}, the emanation point {text} of a bending "
            f"mode (flexible model, 3 terms): {model_name} has no bending modes, so no zones "
            "of them; `--model flexible` includes them."]


# ---- the whole answer -------------------------------------------------------------------------
@dataclass
class DesignResult(Result):
    """``ujoint design``: the operating box, the margins, the least changes, the rules of
    thumb and (the paper's automotive shaft) Fig 14, for one case and model."""

    case: str
    model: str
    box: dict
    excess: dict
    margins: list
    changes: list
    rules: list
    fig14: dict | None = None
    campbell: str | None = None
    figures: dict = field(default_factory=dict)
    options: dict = field(default_factory=dict)  # the model factory's
    notes: list = field(default_factory=list)  # what the model cannot see (missing_zones)

    @property
    def clear(self) -> bool:
        return self.excess["excess"] <= 0

    def _view(self):
        return {"case": self.case, "model": self.model, "clear": self.clear,
                "excess": self.excess["excess"],
                "changes": {c["change"]: {"status": c["status"], "x": c.get("x"),
                                          "describe": c["describe"]} for c in self.changes}}


def design(case: Case, model_name: str | None = None, changes=None, progress=None,
           options: dict | None = None) -> DesignResult:
    """Every design answer for ``case`` on ``model_name`` (default: the case's reference
    model, :func:`comparisons.points.reference_model`; ``options``: its factory's), for the
    ``changes`` named (default: all of :data:`CHANGES`)."""
    options = dict(options or {})
    case = frozen(case)
    say = progress or (lambda text: None)
    name = model_name or points.reference_model(case).name
    spec = models.get(name)
    if not spec.supports("chart"):
        raise InputError(f"design: model {name} has no Floquet chart; choose from "
                         f"{', '.join(models.names('chart'))}")
    name = spec.name
    picked = check_changes(CHANGES if changes is None else changes)
    lo, hi = points.operating_speeds(case)
    box = {"nu": [lo, hi], "rpm": [case.rpm(lo), case.rpm(hi)], "gamma": [0.0, case.gamma_max],
           "torque": [0.0, case.torque(case.gamma_max)]}
    notes = missing_zones(case, name, options)
    say("design: box excess")
    excess = box_excess(_model(case, name, options), lo, hi, case.gamma_max)
    say("design: margins")
    rows = margins(case, name, options)
    done = []
    for c in picked:
        say(f"design: least {CHANGES[c].text}")
        got = least_change(case, c, name, options, at_case=excess)
        if got["status"] == "cleared":  # the margins left at that value
            got["remaining"] = remaining(margins(CHANGES[c].apply(case, got["x"]), name, options))
        done.append(got)
    say("design: rules of thumb")
    rl = rules(case, rows, name, excess["excess"] <= 0, options)
    f14 = None
    if paper.machine(case) == "automotive":
        say("design: Fig 14")
        f14 = fig14(case, name, options)
    return DesignResult(case=case.name, model=name, box=box, excess=excess, margins=rows,
                        changes=done, rules=rl, fig14=f14, options=options, notes=notes)
