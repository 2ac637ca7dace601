"""The machine each comparison runs (like with like): the idealization its models share,
and the case variants a comparison may run instead of the case's own, each with its reason."""

from __future__ import annotations

from reduced_models import RigidNonlinear
from reduced_models.hooke_exact import RigidExactHooke
from ujoint.cases import Case
from ujoint.idealization import same_machine


# ---- the machine each comparison runs (like with like) ------------------------------------
def reduced_nonlinear(case: Case):
    """The non-linear reduced model of the case's idealization: eqs 19-20 where it is the
    paper's (driving-torque law, follower load), else the exact Hooke joint, which implements
    every law (eqs 19-20 would be another machine)."""
    if case.load_law == "driving-torque" and case.load == "follower":
        return RigidNonlinear(case)
    return RigidExactHooke(case)


def beam_machine(case: Case):
    """(case, note): the machine of the rows that set exudyn-beam beside the flexible
    models: the case's own, unless its load law is one the beam does not implement under
    torque (driving-torque, measured-power: they need a torsionally rigid shaft), then the
    case under nominal-power, with the note saying so. Both models of such a row run it."""
    from multibody.model import IMPLEMENTS

    if IMPLEMENTS["beam"].allows("load_law", case.load_law):
        return case, None
    note = (f"run under load law nominal-power: exudyn-beam does not implement "
            f"{case.load_law!r} under torque" + (
                " (with a straight joint every load law linearizes to the same equations)"
                if case.alpha0 == 0.0 and case.delta0 == 0.0 else ""))
    return case.with_idealization(load_law="nominal-power"), note


def machine(*models, note=None, equivalent=()) -> dict:
    """The one idealization ``models`` share (:func:`ujoint.idealization.same_machine`
    refuses a mixed set), with a note on why it is not the case's own; ``equivalent``:
    fields shown not to matter for the comparison (:func:`about_the_axis`)."""
    out = {"idealization": same_machine(*models, equivalent=equivalent),
           "models": [m.name for m in models]}
    if note:
        out["note"] = note
    return out


# small motion about a straight joint's axis: the bearing laws linearize to the same eq 21
# (tests/test_orbit.py: every bearing and load law of the exact joint gives eq 21 there)
AXIS_EQUIVALENT = ("bearing",)
AXIS_NOTE = ("small motion about a straight joint's axis: the moving-axes and fixed-axes "
             "bearing laws linearize to the same equations (eq 21); exudyn-rigid runs the "
             "fixed-axes law, its native spring-damper")


def about_the_axis(case: Case) -> Case:
    """The case for a multibody model whose comparison is the small motion about a straight
    joint's axis: the fixed-axes bearing law (Exudyn's native spring-damper, 4x faster than
    the moving-axes law's user function), equivalent there (:data:`AXIS_EQUIVALENT`)."""
    return case.with_idealization(bearing="fixed-axes")
