"""The driveline rules of thumb beside the Floquet answer: half the lateral criticals, the
bend angle times the speed, the least bend angle and equal angles, each with its verdict on a
case and a flag where the stability analysis disagrees (used by :mod:`comparisons.design`)."""

from __future__ import annotations

import math

from comparisons import points
from ujoint import models
from ujoint.cases import Case

HALF_CRITICAL_BAND = 0.08  # rule of thumb: keep 8 % from half a lateral critical speed
# rule of thumb (Spicer driveline guides: about 5 deg at 3500 rpm, 3.2 deg at 5000 rpm): the
# joint's bend angle times the speed at most about this many rpm deg
ANGLE_SPEED = 17500.0
MIN_ANGLE_DEG = 0.5  # and at least this bend angle (needle rollers need some motion)


def bend_angle(case: Case) -> float:
    """The angle between the driving and the undeflected driven shaft (rad): the driven
    axis is Ry(alpha0) Rx(delta0) e_z, so cos(bend) = cos(alpha0) cos(delta0)."""
    return math.acos(math.cos(case.alpha0) * math.cos(case.delta0))


def rules(case: Case, rows: list[dict], model_name: str, clear: bool,
          options: dict | None = None) -> list[dict]:
    """The driveline rules of thumb for the case, each with its verdict and, where the
    Floquet answer (``rows`` of :func:`margins`; ``clear``: the box is clear) disagrees
    with it, a flag saying how."""
    from reduced_models.frequencies import lateral_pairs, modes_at_rest

    lo, hi = points.operating_speeds(case)
    model = models.make(model_name, case, **(options or {}))
    rest = modes_at_rest(model)
    lateral = rest[0][lateral_pairs(model, rest) >= 0]
    out = []
    bands = [(0.5 * w * (1 - HALF_CRITICAL_BAND), 0.5 * w * (1 + HALF_CRITICAL_BAND), i + 1)
             for i, w in enumerate(lateral)]
    hit = [b for b in bands if b[1] >= lo and b[0] <= hi]
    inside = [r for r in rows if r["status"] == "unstable in the range"]
    missed = [r for r in inside if not any(
        r["first_seen"]["nu"][0] <= b[1] and r["first_seen"]["nu"][1] >= b[0] for b in bands)]
    flags = []
    if missed:
        flags.append("zones the rule misses: " + ", ".join(r["label"] for r in missed))
    if hit and not inside:
        flags.append("the rule is broken, yet no zone is open in the range at gamma_max (the "
                     "2x forced resonance remains: a response question, not stability)")
    out.append({"rule": f"keep {100 * HALF_CRITICAL_BAND:g} % away from half of every lateral "
                        "critical speed",
                "verdict": "broken" if hit else "kept",
                "detail": "; ".join(f"nu_n{i}/2 band {a:.4g}..{b:.4g} ({case.rpm(a):.0f}-"
                                    f"{case.rpm(b):.0f} rpm)" for a, b, i in hit)
                          or f"no band inside {lo:.4g}..{hi:.4g}",
                "flag": "; ".join(flags) or None})
    bend = math.degrees(bend_angle(case))
    n_beta = case.rpm(hi) * bend
    broken = n_beta > ANGLE_SPEED
    flag = None
    if broken and clear:
        flag = "the rule is broken, yet the Floquet analysis finds the range clear"
    elif not broken and not clear:
        flag = "the rule is kept, yet the Floquet analysis finds zones in the range"
    out.append({"rule": f"bend angle x top speed at most {ANGLE_SPEED:.0f} rpm deg",
                "verdict": "broken" if broken else "kept",
                "detail": f"{bend:.3g} deg x {case.rpm(hi):.0f} rpm = {n_beta:.0f} rpm deg",
                "flag": flag})
    out.append({"rule": f"bend angle at least {MIN_ANGLE_DEG:g} deg",
                "verdict": "kept" if bend >= MIN_ANGLE_DEG else "broken",
                "detail": f"{bend:.3g} deg", "flag": None})
    out.append({"rule": "equal joint angles at the two ends of a shaft",
                "verdict": "not applicable",
                "detail": "one joint: the driven shaft turns unevenly at 2x by design (the "
                          "source of every zone here)", "flag": None})
    return out
