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
    cls = _model_class(name)
    opts.check(f"make_model({name!r})", options, opts.keywords(cls, skip=("case", "terms")))
    # fe: the finite-element shaft, a third model, no equations shared; rigid-exact: the
    # exact Hooke joint, every load and bearing law
    return cls(case, terms=terms, **options) if name == "flexible" else cls(case, **options)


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
