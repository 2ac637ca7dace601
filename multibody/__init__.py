"""The paper's machine as an Exudyn multibody model (independent of ``reduced_models``).

:class:`model.ExudynModel` builds it; :func:`simulate.simulate` integrates it;
:func:`frequencies.natural_frequencies` linearizes it at rest.
"""

from .model import DEFAULT_ELEMENTS, MODEL_NAMES, ExudynModel

__all__ = ["ExudynModel", "MODEL_NAMES", "make_model"]


def make_model(name: str, case, elements: int | None = None, **options) -> ExudynModel:
    """Model by CLI name: ``exudyn-rigid`` or ``exudyn-beam`` (``elements``: beam only,
    default :data:`DEFAULT_ELEMENTS`)."""
    from ujoint import options as opts
    from ujoint.errors import InputError

    if name not in MODEL_NAMES:
        raise InputError(f"unknown model {name!r}; choose from {', '.join(MODEL_NAMES)}")
    opts.check(f"make_model({name!r})", options,
               opts.keywords(ExudynModel, skip=("case", "shaft", "elements")))
    shaft = name.split("-", 1)[1]
    if elements is not None and shaft != "beam":
        raise InputError(f"elements applies to exudyn-beam only, not {name}")
    return ExudynModel(case, shaft=shaft, elements=DEFAULT_ELEMENTS if elements is None
                       else elements, **options)
