"""Where the checks look: operating points derived from the case itself.

Every check of :mod:`comparisons.validate` takes its points from the case's own analysis:
its natural frequencies at rest (the rigid model), its parametric zones (the rigid model's
monodromy matrix, classified by kind and modes, never by the paper's numerals) at torques
taken from its operating range, and its practical box (``nu_max``, ``gamma_max``). A case
that declares it is one of the paper's machines (``reference = ...``, :mod:`comparisons.paper`)
is looked at where the paper looked (its section 6 torque, Fig 15, section 8), so that its
results can be set beside the paper's; no other case ever sees a paper number.

The points come from the **reference model** of the case (:func:`reference_model`): the
rigid model (eq 21) where it describes the shaft (its bearing frequencies within 3 % of the
flexible shaft's, :mod:`reduced_models.validity`), else the flexible model (Galerkin, 4
terms), whose two lowest modes are the bearing pair; the checks then compare the flexible
models and the beam (:func:`rigid_valid`).

Each function returns its points or raises :class:`NotApplicable` with the reason, which
the report prints in place of the check.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.frequencies import natural_frequencies
from reduced_models.stability import zones
from reduced_models.validity import rigid_validity
from ujoint.cases import Case

from . import paper


class NotApplicable(Exception):
    """The check has nothing to compare on this case; the message says why."""


# 0.4 gamma_max: the laboratory's 0.00084 (paper: 0.0008), the automotive's 0.0002 (the paper's)
GROWTH_SHARE = 0.4
# a quarter of that for the non-linear and forced responses (the paper: 0.0002 on the
# laboratory, where it looks at Fig 15 and section 8)
RESPONSE_SHARE = 0.25


def straight(case: Case) -> Case:
    return case.replace(alpha0=0.0, delta0=0.0)


REFERENCE_TERMS = 4  # the flexible reference: its bearing pair converged to 1e-5


@lru_cache(maxsize=32)
def _rigid_validity(case: Case):
    return rigid_validity(case)


def rigid_valid(case: Case) -> bool:
    """Whether the rigid model describes the shaft (:func:`reduced_models.validity.rigid_validity`)."""
    return _rigid_validity(case).valid


def rigid_reason(case: Case) -> str:
    """The number that decides :func:`rigid_valid`, in words."""
    return _rigid_validity(case).reason


def require_rigid(case: Case, what: str):
    """NotApplicable unless the rigid model describes the shaft: ``what`` is the check's
    reason for needing it."""
    if not rigid_valid(case):
        raise NotApplicable(f"{rigid_reason(case)}; {what}")


def reference_model(case: Case):
    """The linear model the points come from: the rigid model where it describes the shaft,
    else the flexible one (module docstring)."""
    return RigidLinear(case) if rigid_valid(case) else FlexibleLinear(case, REFERENCE_TERMS)


def rest_frequencies(case: Case):
    """nu_n1, nu_n2 at rest of the reference model (the case's bearing pair)."""
    return tuple(float(x) for x in natural_frequencies(reference_model(case)).nu_n[:2])


def operating_speeds(case: Case) -> tuple[float, float]:
    """(nu_lo, nu_hi): the case's operating speeds, from its ``nu_min`` where it states one,
    else from 0.2 nu_n1 (or half nu_max where that is lower): below that the zones of high
    order crowd together, each narrower and more damped than the last, and no machine runs
    there for long."""
    if case.nu_min is not None:
        return float(case.nu_min), float(case.nu_max)
    return min(0.2 * rest_frequencies(case)[0], 0.5 * case.nu_max), float(case.nu_max)


def growth_gamma(case: Case) -> float:
    """The torque of the growth and zone-edge checks: the paper's section 6 torque for its
    machines, else GROWTH_SHARE of the case's gamma_max."""
    m = paper.machine(case)
    return paper.SECTION6_GAMMA[m] if m else GROWTH_SHARE * case.gamma_max


def response_gamma(case: Case) -> float:
    m = paper.machine(case)
    if m == "laboratory":
        return paper.FORCED["gamma"]
    return RESPONSE_SHARE * growth_gamma(case)


def emanation_points(case: Case):
    """First-order emanation points of the rigid model at rest (eqs 39-40), sorted:
    ``{(kind, modes): nu}``."""
    n1, n2 = rest_frequencies(case)
    return {("difference", (1, 2)): 0.5 * (n2 - n1), ("principal", (1,)): n1,
            ("sum", (1, 2)): 0.5 * (n1 + n2), ("principal", (2,)): n2}


def zone_title(case: Case, kind: str, modes) -> str:
    """``principal nu1`` etc., with the paper's numeral for its machines (``zone I``)."""
    modes = tuple(modes)
    text = {("principal", (1,)): "principal nu1", ("principal", (2,)): "principal nu2",
            ("sum", (1, 2)): "sum (nu1+nu2)/2",
            ("difference", (1, 2)): "difference (nu2-nu1)/2"}.get((kind, modes), f"{kind} {modes}")
    name = paper.zone_name(paper.machine(case), kind, modes, 1)
    return f"zone {name} ({text})" if name else text


@lru_cache(maxsize=32)
def _rigid_zones(case: Case, gamma: float):
    n1, n2 = rest_frequencies(case)
    return zones(reference_model(case), gamma, 0.5 * n1, 1.15 * n2, n_scan=2001).intervals


def rigid_zones(case: Case, gamma: float) -> dict:
    """The straight-joint reference model's first-order zones at ``gamma`` between 0.5 nu_n1
    and 1.15 nu_n2: ``{(kind, modes): interval}`` (principal 1, sum 1+2, principal 2, as
    far as they are open at this torque)."""
    out = {}
    for iv in _rigid_zones(straight(case), float(gamma)):
        key = (iv["kind"], tuple(iv["modes"]))
        if iv["order"] == 1 and key in emanation_points(case) and key not in out:
            out[key] = iv
    return out


def zone(case: Case, gamma: float, kind="principal", modes=(1,)) -> dict:
    z = rigid_zones(case, gamma).get((kind, tuple(modes)))
    if z is None:
        nu_e = emanation_points(case)[(kind, tuple(modes))]
        around = [iv for iv in _rigid_zones(straight(case), float(gamma))
                  if iv["nu_lo"] <= nu_e <= iv["nu_hi"]]
        why = (f"it has merged with its neighbours into one band nu = {around[0]['nu_lo']:.4g}.."
               f"{around[0]['nu_hi']:.4g}" if around else "damping keeps it closed at this torque")
        raise NotApplicable(f"the rigid model has no separate {zone_title(case, kind, modes)} "
                            f"zone at Gamma = {gamma:.3g}: {why}")
    return z


def growth_points(case: Case, gamma: float) -> dict:
    """Centres of the open zones (principal nu1, sum, principal nu2) and the stable
    midpoints between neighbours that do not touch: ``{label: nu}``."""
    z = rigid_zones(case, gamma)
    order = [("principal", (1,)), ("sum", (1, 2)), ("principal", (2,))]
    open_ = [k for k in order if k in z]
    if not open_:
        # damping keeps every zone closed: the models' decay rates at the emanation points
        # (where the zones would open) are still a comparison of magnitudes
        em = emanation_points(case)
        return {f"stable at the {zone_title(case, *k).split(' (')[0]} emanation point": em[k]
                for k in order}
    pts = {zone_title(case, *k): 0.5 * (z[k]["nu_lo"] + z[k]["nu_hi"]) for k in open_}
    for a, b in zip(open_, open_[1:]):
        if z[a]["nu_hi"] < z[b]["nu_lo"]:
            pts[f"stable between {zone_title(case, *a).split(' (')[0]} and "
                f"{zone_title(case, *b).split(' (')[0]}"] = 0.5 * (z[a]["nu_hi"] + z[b]["nu_lo"])
    return pts


EDGE_START_FRACTIONS = (0.04, 0.08, 0.15, 0.25)


def edge_brackets(case: Case, gamma: float):
    """Start of the zone-edge search of the principal nu1 zone, placed from the rest
    frequency alone, never from the reference edges: ``(inner, lower candidates, upper
    candidates)`` with inner = nu_n1 and candidates nu_n1 (1 -+ f) for f in
    EDGE_START_FRACTIONS, nearest first (the search starts from the nearest one the model
    under test finds stable). Not applicable when the rigid model's zone is not open or
    reaches past the outermost candidates (it merges with its neighbours at this torque)."""
    n1 = rest_frequencies(case)[0]
    z = zone(case, gamma)
    f = EDGE_START_FRACTIONS
    if not (z["nu_lo"] > n1 * (1 - f[-1]) and z["nu_hi"] < n1 * (1 + f[-1])):
        raise NotApplicable(f"the principal nu1 zone at Gamma = {gamma:.3g} "
                            f"({z['nu_lo']:.4g}..{z['nu_hi']:.4g}) reaches past nu_n1 +-"
                            f"{100 * f[-1]:.0f} %: its edges cannot be bracketed apart from "
                            "the neighbouring zones")
    if not z["nu_lo"] < n1 < z["nu_hi"]:
        raise NotApplicable(f"nu_n1 = {n1:.4g} lies outside the principal nu1 zone "
                            f"({z['nu_lo']:.4g}..{z['nu_hi']:.4g}) at Gamma = {gamma:.3g}")
    return n1, [n1 * (1 - x) for x in f], [n1 * (1 + x) for x in f]


def nonlinear_point(case: Case):
    """(nu, Gamma) of the non-linear response check: Fig 15's point for the paper's
    laboratory; otherwise the centre of the principal nu1 zone at the response torque."""
    if paper.machine(case) == "laboratory":
        return paper.FIG15["nu"], paper.FIG15["gamma"]
    g = response_gamma(case)
    z = zone(case, g)
    return 0.5 * (z["nu_lo"] + z["nu_hi"]), g


def resonance_speed(model, mode: int) -> float:
    """The speed nu at which the joint's 2 nu excitation meets mode ``mode`` (0-based) of
    ``model`` at that speed: 2 nu = nu_n(nu), by fixed-point iteration from the rest
    frequency (the gyroscopic shift with speed is small: 1.5 % for the automotive tube,
    1e-4 for the laboratory rod, so a few iterations converge to 1e-10)."""
    nu = 0.5 * float(natural_frequencies(model).nu_n[mode])
    for _ in range(50):
        new = 0.5 * float(natural_frequencies(model, nu).nu_n[mode])
        if abs(new - nu) <= 1e-12 * nu:
            return new
        nu = new
    return nu


def plane_mode(model, pair: int, plane: str = "x") -> int:
    """Index (ascending at rest) of the ``plane`` ("x": U, "y": V) mode of lateral pair
    ``pair`` of a reduced model: at rest the planes decouple, so each mode lies in one. The
    order is not fixed: the laboratory's x-plane bending mode is the upper of its pair, the
    automotive tube's the lower (kx < ky), and on stiff bearings the pair splits by 6 %
    (the tube example: 1.660 y, 1.768 x), so a sweep that watches U must follow the x mode."""
    from reduced_models.frequencies import lateral_pairs, modes_at_rest

    nu, V = modes_at_rest(model)
    half = getattr(model, "n_base", V.shape[0]) // 2  # F (x) coordinates, then G (y)
    pairs = lateral_pairs(model, (nu, V))
    for k in np.flatnonzero(pairs == pair):
        x_share = np.linalg.norm(V[:half, k]) / np.linalg.norm(V[:2 * half, k])
        if (x_share > 0.5) == (plane == "x"):
            return int(k)
    raise ValueError(f"{model.name} has no {plane}-plane mode in lateral pair {pair}")


def bending_grid(model):
    """Speeds around the resonance 2 nu = nu_n of the first bending mode in the x plane (the
    sweep watches U at mid-span): +-1.2 % in 5 speeds, or +-2.5 damping ratios of that mode
    in 9 where that is wider (the tube example's bending mode, damped 6.4 % by its stiff
    bearings, peaks broadly)."""
    k = plane_mode(model, 1, "x")
    centre = resonance_speed(model, k)
    zeta = float(natural_frequencies(model, centre).damping_ratio[k])
    span = 2.5 * zeta
    return centre * (1 + (np.linspace(-0.012, 0.012, 5) if span <= 0.012
                          else np.linspace(-span, span, 9)))


def forced_points(case: Case):
    """(Gamma, nu_off, nu_candidate) of the forced-response check: section 8's for the
    paper's laboratory; otherwise nu_n2 / 2 (the rigid model at rest) and 0.66 of it."""
    if case.alpha0 == 0.0 and case.delta0 == 0.0:
        raise NotApplicable("the joint is straight (alpha0 = delta0 = 0): nothing forces the "
                            "shaft (the forcing is proportional to the joint angles)")
    if paper.machine(case) == "laboratory":
        pts = paper.FORCED["gamma"], paper.FORCED["nu_off"], paper.FORCED["nu_candidate"]
    else:
        nu_c = 0.5 * rest_frequencies(case)[1]
        pts = response_gamma(case), 0.66 * nu_c, nu_c
    why = _forced_instability(case, pts[0])
    if why:
        raise NotApplicable(why)
    return pts


# the speeds the forced check sweeps, as fractions of the resonance speed (checks/forced.py)
FORCED_SPAN = (-0.09, 0.015)


@lru_cache(maxsize=32)
def _forced_instability(case: Case, gamma: float) -> str | None:
    """Why the forced check does not apply, or None (cached: the plan, the run and the
    check all ask). Where the rigid model is parametrically unstable inside the swept
    speeds, the periodic steady state there is unstable and a response from rest grows:
    the branches' stability verdicts and the flexible path's largest responses over 60
    revolutions would judge the zone, not the forced resonance (the automotive tube: its
    principal nu1 zone, opened by the 10 / 10 deg joint, lies at 0.0358..0.0363, inside the
    sweep around nu_n2 / 2 = 0.0371)."""
    import numpy as np

    from reduced_models.stability import floquet

    ref = reference_model(case)
    centre = resonance_speed(ref, 1)
    nus = centre * (1 + np.linspace(FORCED_SPAN[0], FORCED_SPAN[1], 41))
    g = floquet(ref, nus, gamma).growth_per_revolution()
    if not np.any(g > 0):
        return None
    bad = nus[g > 0]
    return (f"the {ref.name} model is parametrically unstable at nu = {bad.min():.4g}..{bad.max():.4g} "
            f"(growth up to {g.max():.3g} per revolution at Gamma = {gamma:.3g}), inside the "
            f"speeds swept around the resonance nu = {centre:.4g}: the steady state is unstable "
            "there and a response grows, so the resonance curves would judge that zone, not "
            "the forced resonance")
