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

__all__ = ["FlexibleLinear", "RigidLinear", "RigidNonlinear", "make_model"]


def make_model(name: str, case, **options):
    """A reduced model by its registry name (:mod:`ujoint.models`); ``options``: its
    factory's keywords (e.g. ``terms`` of the flexible model, default 3)."""
    from ujoint import models

    return models.make(name, case, family=models.REDUCED, **options)
