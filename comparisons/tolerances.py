"""Every tolerance of the cross-validation suite, with why it has that value.

One table, read by the checks (:func:`tolerance`), by their tests, and by docs/validate.md,
whose tolerance table is generated from it (``python -m comparisons.tolerances`` prints it;
tests/test_docs.py fails when the page and the table differ).

``kind``: "rel" (a fraction of the reference), "abs" (in ``unit``), "at_most" / "at_least"
(a bound on the value).
"""

from __future__ import annotations

from dataclasses import dataclass

from ujoint.models import EXUDYN_RIGID


@dataclass(frozen=True)
class Tolerance:
    check: str
    quantity: str
    value: float
    kind: str
    unit: str
    why: str

    def text(self) -> str:
        if self.kind == "rel":
            return f"{100 * self.value:g} %"
        sign = {"abs": "", "at_most": "<= ", "at_least": ">= "}[self.kind]
        return f"{sign}{self.value:g}" + (f" {self.unit}" if self.unit else "")


TOLERANCES = {t.check + ":" + t.quantity: t for t in (
    Tolerance("frequencies", "between models", 0.01, "rel", "",
              "the printed rotary form of the reduced model is 0.6 % above the weak form on "
              "the automotive tube; the beam's mesh error at 64 elements 0.035 %"),
    Tolerance("frequencies", "validity of the rigid model", 0.03, "rel", "",
              "the rigid model's bearing modes against the flexible model's: beyond 3 % the "
              "shaft's flexibility is part of the bearing modes and the rigid model is not "
              "the shaft"),
    Tolerance("kinematics", "spin against the model's own exact joint", 2e-6, "abs", "",
              "generalized-alpha's velocity error at 1024 steps per revolution is 4.6e-7"),
    Tolerance("kinematics", "second-order truncation matched", 2e-6, "abs", "",
              "as above: the closed-form truncation is O(angle^4)"),
    Tolerance("growth", "time response against Floquet", 0.05, "rel", "",
              "the one-period map fitted on 6 e-folds: measured agreement 1e-4 to 5e-3"),
    Tolerance("growth", "time response floor", 1e-3, "abs", "/rev",
              "what the fitted one-period map resolves of a rate near zero over 40 "
              "revolutions (the tolerance is 5 % of the rate or this, whichever is larger)"),
    Tolerance("growth", "multipliers mode by mode", 1e-3, "abs", "/rev",
              f"{EXUDYN_RIGID}'s step error at the default step is 2e-4 per revolution"),
    Tolerance("growth", "multipliers pair by pair (flexible shaft)", 0.05, "rel", "",
              "of the larger of the rate and the pair's rate without torque (a rate near zero "
              "is the difference of the torque's drive and the damping, each known to a few "
              "%), or the multipliers' own error estimate; the beam's mesh error at 32 "
              "elements is 0.3 % in the second bending pair's frequency"),
    Tolerance("growth", "beam pair against the flexible model", 0.05, "rel", "",
              "the time-response fits, set beside the beam's own multipliers (its value): of "
              "the larger of the rate and the pair's rate without torque, or the window's "
              "resolution 0.1 / window"),
    Tolerance("angled-joint", "mode by mode against rigid-exact", 5e-4, "abs", "/rev",
              "twice exudyn-rigid's step error in the sum zone; a twentieth of the smallest "
              "difference between two load laws"),
    Tolerance("angled-joint", "eq 21 beside rigid-exact (not counted)", 0.05, "rel", "",
              "what the first-order linearization in the joint angles leaves out"),
    Tolerance("zone-edge", "edge from the multipliers' root", 1e-4, "abs", "nu",
              "Brent's method to 1e-6 on a spectral radius accurate to 1e-5"),
    Tolerance("zone-edge", "edge from bisection of fitted growth", 2e-4, "abs", "nu",
              "the bracket is narrowed to 1e-4; the fit's sign is reliable 1e-4 from the edge"),
    Tolerance("nonlinear", "peak between the non-linear models", 0.10, "rel", "",
              "the bearing laws of the two models agree to O(angle^2) at 30-40 deg"),
    Tolerance("nonlinear", "attractor amplitude between the non-linear models", 0.10, "rel", "",
              "the bearing laws of the two models agree to O(angle^2): 8 % at the "
              "attractor's 17 deg"),
    Tolerance("nonlinear", "bounded", 80.0, "at_most", "deg",
              "a response that stays below 80 deg is bounded by the non-linearity"),
    Tolerance("nonlinear", "linear growth factor", 100.0, "at_least", "",
              "the linear model must grow without bound (x100 over its run)"),
    Tolerance("forced", "peak location", 0.01, "rel", "",
              "rigid and flexible nu_n2 differ by 0.45 % on the laboratory shaft"),
    Tolerance("forced", "peak speed between branches", 0.001, "rel", "",
              "the models' nu_n2 agree to 5e-5 (exudyn-rigid against eq 21); the branch's "
              "peak vertex is good to 1e-5; in the linear regime the softening shifts the "
              "peak by 2.5e-5 (measured on the laboratory)"),
    Tolerance("forced", "peak amplitude between branches", 0.02, "rel", "",
              "a damping ratio of 0.14 %: a frequency error of 5e-5 moves the peak "
              "amplitude by 0.2 %; the modelled bearing laws agree to O(angle^2)"),
    Tolerance("forced", "fold speed between the non-linear models", 0.005, "rel", "",
              "the folds sit where the softened frequency meets 2 nu; the two models' "
              "bearing law is the same, their frequencies agree to 5e-5"),
    Tolerance("forced", "orbit replayed by a time response", 0.01, "rel", "",
              "a time response from the branch's start (a multibody model at half the map's "
              "steps, a reduced one at its default tolerance) stays on the orbit: its last "
              "period's amplitude against the branch's (light damping: a wrong orbit drifts "
              "by its distance to the true one)"),
    Tolerance("flutter", "undamped growth against Floquet", 0.05, "rel", "",
              "the rate is ~1e-4 per revolution; 1024 steps per revolution keep the "
              "integrator's damping below 1 % of it"),
    Tolerance("flutter", "neutral growth (conservative load)", 1e-4, "at_most", "/rev",
              "what a fit resolves of a neutral system over 200 revolutions"),
    Tolerance("flutter", "corner growth against Floquet", 0.05, "rel", "",
              f"{EXUDYN_RIGID}'s own multipliers at the corners against the Floquet engine's, "
              "by magnitude (or the floor below, whichever is larger)"),
    Tolerance("flutter", "corner growth floor", 1e-3, "abs", "/rev",
              f"{EXUDYN_RIGID}'s step error in its multipliers, 2e-4 per revolution"),
    Tolerance("flutter", "corner fit against the model's own multipliers", 0.05, "rel", "",
              "a time-response fit further than this from the model's own multipliers failed "
              "as a measurement (reported beside, never as the model's value)"),
    Tolerance("driveline-kinematics", "every shaft's speed against the exact chain", 1e-6,
              "abs", "", "generalized-alpha's step error in the rigid chain's speeds at 720 "
              "steps a revolution is 7e-8 (second order)"),
    Tolerance("driveline-kinematics", "constant velocity at the output", 1e-9, "at_most", "",
              "a Z's and a W's multibody output is constant to 4e-12 (the crosses cancel "
              "exactly at every step; Newton's tolerance is 1e-10)"),
    Tolerance("driveline-residual", "fluctuation against the closed form", 1e-6, "abs", "",
              "both exact; the extremes are located by Brent's method to 1e-12 in the angle"),
    Tolerance("driveline-residual", "constant velocity in the exact chain", 1e-12, "at_most", "",
              "the vector construction is exact: a constant-velocity chain is constant to "
              "round-off"),
    Tolerance("driveline-frequencies", "lumped chain against the continuous shafts", 1e-3,
              "rel", "", "the chain converges at second order in the element (measured 2.0 "
              "on the propeller shafts): 64 elements leave 2e-5 on their tube's mode"),
    Tolerance("driveline-growth", "multibody growth against the exact chain", 0.01, "rel", "",
              "measured 6e-5 in a Z's cancelled coupling mode (the residual of the two joints' "
              "modulations, which magnifies every small difference) and 5e-5 in its tube's mode"),
    Tolerance("driveline-growth", "linear growth against the exact chain", 0.05, "rel", "",
              "the linear model is first order in each joint's harmonic R: O(R) of the width "
              "(0.4 % at 3 deg in the tube's mode; R is 1.5 % at 10 deg)"),
    Tolerance("driveline-growth", "floor", 1e-6, "abs", "/rev",
              "the multipliers' resolution (finite-difference shooting and period maps)"),
    Tolerance("driveline-zones", "edges between families", 1e-3, "rel", "",
              "the multibody chain's period error and its crosses' small inertia shift the "
              "zones by 2.4e-5"),
    Tolerance("driveline-zones", "multibody width against the exact chain", 0.01, "rel", "",
              "as its growth: 1.2e-4 in a Z's cancelled coupling mode"),
    Tolerance("driveline-zones", "linear width against the exact chain", 0.05, "rel", "",
              "as its growth: first order in R"),
    Tolerance("driveline-zones", "linear zone's displacement against its validity estimate",
              0.30, "rel", "", "the estimate is the dropped term's first-order shift (on the "
              "rig at 10 deg within 20 %)"),
    Tolerance("driveline-zones", "multibody zone extrapolated to a zero step and massless crosses",
              1e-6, "at_most", "", "the multibody chain's zones sit 2.4e-5 low at 400 steps a "
              "revolution: its integrator's period error (omega h)^2 / 12 = 2.1e-5 and its "
              "crosses' and yokes' inertia (1e-5 of a node's), 3e-6; extrapolated in both the "
              "remainder is 2e-9 on the Z propeller shaft (the map about the periodic motion)"),
    Tolerance("driveline-flutter", "growth off the zones", 2e-6, "at_most", "/rev",
              "the multipliers' resolution: 1e-8 to 1e-7 a period"),
    Tolerance("driveline-combination", "zone centre between families", 0.01, "rel", "",
              "the bound asked for; measured 1.0e-3 on the Z propeller shaft at 32 beam elements "
              "(4.1e-3 at 16), about the beam's own stiffness error (its first bending 0.14 % "
              "high at 32)"),
    Tolerance("driveline-combination", "growth at the zone centres", 0.10, "rel", "",
              "reported beside: the reduced growth moves by 6 % from 1 to 4 torsion elements a "
              "shaft (not converged); at 1 the multibody's is 2.7 % above it on the Z propeller "
              "shaft, 31 % on a spindle with 6 and 4 deg joints"),
    Tolerance("driveline-combination", "multibody growth floor", 2e-4, "abs", "/rev",
              "what one strobed run of 100 revolutions resolves: off its zones the multibody "
              "driveline's largest multiplier is within 1e-4 a period of the unit circle"),
)}


def tolerance(check: str, quantity: str) -> float:
    """The value of one tolerance (KeyError names the missing entry)."""
    try:
        return TOLERANCES[f"{check}:{quantity}"].value
    except KeyError:
        raise KeyError(f"no tolerance {quantity!r} for check {check!r} in "
                       "comparisons.tolerances.TOLERANCES") from None


def markdown() -> str:
    """The table of docs/validate.md."""
    rows = ["| check | quantity | tolerance | why |", "|---|---|---|---|"]
    rows += [f"| {t.check} | {t.quantity} | {t.text()} | {t.why} |" for t in TOLERANCES.values()]
    return "\n".join(rows)


if __name__ == "__main__":
    print(markdown())
