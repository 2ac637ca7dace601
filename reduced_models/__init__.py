"""The paper's reduced models and the analyses that run on them.

Models (no analysis imports): :class:`rigid.RigidLinear` (eq 21),
:class:`rigid.RigidNonlinear` (eqs 19-20), :class:`flexible.FlexibleLinear` (eq 31),
:class:`fe.FiniteElementShaft` (Hermite finite elements, independent of eq 31),
:class:`hooke_exact.RigidExactHooke` (a rigid shaft on an exact Hooke joint, every law).
Analyses (take any model through :mod:`system`): :mod:`frequencies`, :mod:`flutter`,
:mod:`response`. Plotting: :mod:`plotting`.
"""

from .flexible import FlexibleLinear
from .rigid import RigidLinear, RigidNonlinear

__all__ = ["FlexibleLinear", "RigidLinear", "RigidNonlinear", "make_model", "MODEL_NAMES"]

MODEL_NAMES = ("rigid", "rigid-linear", "rigid-nonlinear", "rigid-exact", "flexible", "fe")


def make_model(name: str, case, terms: int = 3, **options):
    """Model by CLI name; ``rigid`` is the linear rigid model (eq 21)."""
    from ujoint import options as opts
    from ujoint.errors import InputError

    if name not in MODEL_NAMES:
        raise InputError(f"unknown model {name!r}; choose from {', '.join(MODEL_NAMES)}")
    opts.check(f"make_model({name!r})", options, opts.keywords(_model_class(name),
                                                               skip=("case", "terms")))
    if name in ("rigid", "rigid-linear"):
        return RigidLinear(case, **options)
    if name == "rigid-nonlinear":
        return RigidNonlinear(case, **options)
    if name == "rigid-exact":  # the exact Hooke joint, every load and bearing law
        from .hooke_exact import RigidExactHooke

        return RigidExactHooke(case, **options)
    if name == "flexible":
        return FlexibleLinear(case, terms=terms, **options)
    if name == "fe":  # the finite-element shaft: a third model, no equations shared
        from .fe import FiniteElementShaft

        return FiniteElementShaft(case, **options)
    raise InputError(f"unknown model {name!r}; choose from {', '.join(MODEL_NAMES)}")


def _model_class(name: str):
    """The class :func:`make_model` builds for ``name`` (its options are its keywords)."""
    if name == "rigid-exact":
        from .hooke_exact import RigidExactHooke

        return RigidExactHooke
    if name == "fe":
        from .fe import FiniteElementShaft

        return FiniteElementShaft
    return {"rigid": RigidLinear, "rigid-linear": RigidLinear, "rigid-nonlinear": RigidNonlinear,
            "flexible": FlexibleLinear}[name]
