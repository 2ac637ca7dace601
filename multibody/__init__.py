"""The paper's machine as an Exudyn multibody model (independent of ``reduced_models``).

:class:`model.ExudynModel` builds it; :func:`simulate.simulate` integrates it;
:func:`frequencies.natural_frequencies` linearizes it at rest.
"""

from .model import ExudynModel

__all__ = ["ExudynModel", "make_model"]


def make_model(name: str, case, elements: int | None = None, **options) -> ExudynModel:
    """An Exudyn model by its registry name (:mod:`ujoint.models`): ``exudyn-rigid`` or
    ``exudyn-beam`` (``elements``: beam only, None the default
    :data:`model.DEFAULT_ELEMENTS`)."""
    from ujoint import models

    if elements is not None:
        options["elements"] = elements
    return models.make(name, case, family=models.MULTIBODY, **options)
