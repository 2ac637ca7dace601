"""The one model registry: every model the tool knows, with what it declares.

Pattern: scipy's ``integrate._ivp`` ``METHODS`` table. Every consumer (the command line's
choices and flag refusals, ``validate`` and its checks, :mod:`comparisons.testing`, the
batches of time responses) looks a model up here and dispatches through its row; none
decides a model's family or start by its name. Adding a model is one :func:`register`
call (``docs/architecture.md``).

The contract of a row (:class:`ModelSpec`):

1. ``name``: the model's name (the CLI's ``--model``, the label in every report); the
   model object's ``name`` attribute is this name (:func:`spec_of` finds the row by it).
2. ``family``: :data:`REDUCED` (``reduced_models``: a linear periodic system through
   ``LinearModel.coefficients``, or a non-linear one integrated directly) or
   :data:`MULTIBODY` (``multibody``: an Exudyn machine). The family says which flags of the
   run (step settings, tolerances) apply, nothing else.
3. ``factory``: ``"module:callable"`` (or the callable) building the model from ``(case, **options)``;
   ``fixed``: keywords the factory always gets (they make this row's model);
   ``refuses``: factory keywords this row does not take (with ``fixed`` removed, every
   other keyword of the factory is an option of :func:`make`, unknown ones refused).
4. ``flags``: CLI flag (argparse dest) -> factory keyword it sets; ``analysis_flags``: CLI
   flag -> the analyses in which it is an option of the analysis instead (e.g. the beam's
   ``--modes`` of its period map).
5. ``reads``: the case's idealization fields this model reads beyond the family's common
   ones (a flag that overrides a field no model of the command reads is refused).
6. ``analyses``: analysis name -> ``"module:function"``; the function takes the model first.
   A model without an analysis is refused by it with the models that have it.
7. ``start``: ``"module:function"`` mapping ``(model, gamma0, beta0)`` (the bearing-end
   angles, rad) to the model's own start (a state vector, or the angles themselves);
   None: the model runs no time response.
8. ``validity``: ``"module:function"`` ``(model, pairs) -> (dict, line)``: whether the
   model describes the case's shaft, with the number that decides.
9. ``methods``: the Floquet engines (``--method`` beyond the default monodromy) its
   ``floquet`` and ``zones`` take; ``multipliers_from``: how its multipliers are found.
11. ``machine``: what the factory's case is: :data:`JOINT` (a single-joint case,
   :class:`ujoint.case.Case`) or :data:`DRIVELINE` (a chain of joints,
   :class:`ujoint.driveline_case.Driveline`). Consumers list a machine's models only
   (:func:`names`).
10. ``frequency_reference``: (model, modes, options of this model, options of the
   reference): the comparison of the ``frequencies`` check, this model's lowest ``modes``
   at rest against the reference's; None: not compared there.

Factories and analyses are named by path and imported on first use, as entry points are:
the core imports no model package (``tests/test_layers.py``), and ``ujoint --help`` does not
import Exudyn.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

from .errors import InputError

REDUCED, MULTIBODY = "reduced", "multibody"
FAMILIES = (REDUCED, MULTIBODY)
JOINT, DRIVELINE = "joint", "driveline"
MACHINES = (JOINT, DRIVELINE)
# the analyses a row may declare (the CLI command of each has the same name)
ANALYSES = ("frequencies", "floquet", "zones", "chart", "flutter", "simulate", "continue",
            "attractor", "replay", "campbell")

# ---- the names (the one place each is spelled) ------------------------------------------
RIGID_LINEAR = "rigid-linear"
RIGID_NONLINEAR = "rigid-nonlinear"
RIGID_EXACT = "rigid-exact"
FLEXIBLE = "flexible"
FE = "fe"
EXUDYN_RIGID = "exudyn-rigid"
EXUDYN_BEAM = "exudyn-beam"
TORSION = "driveline-torsion"
TORSION_EXACT = "driveline-torsion-exact"
EXUDYN_TORSION = "exudyn-driveline-torsion"
LATERAL = "driveline-lateral"
EXUDYN_LATERAL = "exudyn-driveline-lateral"
RIGID_ALIAS = "rigid"  # the CLI's short name of rigid-linear (eq 21)


def _frozen(d) -> Mapping:
    return MappingProxyType(dict(d))


@dataclass(frozen=True)
class ModelSpec:
    """One row of the registry (the numbered contract in the module docstring)."""

    name: str
    family: str
    factory: str
    summary: str
    analyses: Mapping = field(default_factory=dict)
    fixed: Mapping = field(default_factory=dict)
    refuses: tuple = ()
    flags: Mapping = field(default_factory=dict)
    analysis_flags: Mapping = field(default_factory=dict)
    reads: tuple = ()
    start: str | None = None
    validity: str | None = None
    frequency_reference: tuple | None = None
    methods: tuple = ()
    multipliers_from: str = "its monodromy matrix"
    aliases: tuple = ()
    machine: str = JOINT

    def __post_init__(self):
        if self.family not in FAMILIES:
            raise ValueError(f"model {self.name}: family must be one of {FAMILIES}")
        if self.machine not in MACHINES:
            raise ValueError(f"model {self.name}: machine must be one of {MACHINES}")
        unknown = set(self.analyses) - set(ANALYSES)
        if unknown:
            raise ValueError(f"model {self.name}: unknown analyses {sorted(unknown)}")
        for k in ("analyses", "fixed", "flags", "analysis_flags"):
            object.__setattr__(self, k, _frozen(getattr(self, k)))

    # -- what it is ----------------------------------------------------------------------
    @property
    def multibody(self) -> bool:
        return self.family == MULTIBODY

    def supports(self, analysis: str) -> bool:
        return analysis in self.analyses

    def analysis(self, analysis: str):
        """The function running ``analysis`` on this model (first argument: the model)."""
        if analysis not in self.analyses:
            have = ", ".join(names(analysis)) or "none"
            raise InputError(f"{analysis} is not available for model {self.name}; models "
                             f"with it: {have}")
        return resolve(self.analyses[analysis])

    def factory_callable(self):
        return resolve(self.factory)

    def options(self) -> frozenset:
        """The keywords :func:`make` takes for this row (the factory's, less the fixed and
        the refused ones)."""
        from .options import keywords

        return keywords(self.factory_callable(), skip=("case", *self.fixed, *self.refuses))

    def start_state(self, model, gamma0: float, beta0: float):
        """The model's own start for the bearing-end angles (rad)."""
        if self.start is None:
            raise InputError(f"model {self.name} runs no time response (no start mapping)")
        return resolve(self.start)(model, gamma0, beta0)

    def validity_of(self, model, pairs=None):
        """(dict, line): whether ``model`` describes its case, with the number that decides."""
        if self.validity is None:
            return ({"model": self.name, "valid": None, "reason": "not assessed"},
                    "not assessed for this model")
        return resolve(self.validity)(model, pairs)


def resolve(path):
    """``"module:attr"`` -> the object (imported now); an object is itself (a row may name
    its factory or analyses directly, e.g. a user's model registered at run time)."""
    if not isinstance(path, str):
        return path
    module, _, attr = path.partition(":")
    return getattr(importlib.import_module(module), attr)


# ---- the table --------------------------------------------------------------------------
MODELS: dict[str, ModelSpec] = {}


def register(spec: ModelSpec, replace: bool = False) -> ModelSpec:
    """Add ``spec`` to the registry (``replace``: overwrite a row of the same name)."""
    taken = {a: n for n, s in MODELS.items() for a in (n, *s.aliases)}
    for key in (spec.name, *spec.aliases):
        if key in taken and not (replace and taken[key] == spec.name):
            raise ValueError(f"model name {key!r} is already registered")
    MODELS[spec.name] = spec
    return spec


def unregister(name: str) -> None:
    MODELS.pop(name, None)


def get(name: str) -> ModelSpec:
    """The row of ``name`` (or an alias); :class:`InputError` naming the choices."""
    if name in MODELS:
        return MODELS[name]
    for s in MODELS.values():
        if name in s.aliases:
            return s
    raise InputError(f"unknown model {name!r}; choose from {', '.join(all_names())}")


def all_names(aliases: bool = True) -> tuple:
    out = []
    for s in MODELS.values():
        out.append(s.name)
        if aliases:
            out.extend(s.aliases)
    return tuple(out)


def names(analysis: str | None = None, family: str | None = None, aliases: bool = False,
          machine: str | None = JOINT) -> tuple:
    """Names of the models with ``analysis`` (and of ``family``) of ``machine`` (None:
    every machine), in table order."""
    out = []
    for s in MODELS.values():
        if (analysis is None or s.supports(analysis)) and (family is None or s.family == family) \
                and (machine is None or s.machine == machine):
            out.append(s.name)
            if aliases:
                out.extend(s.aliases)
    return tuple(out)


def spec_of(model) -> ModelSpec:
    """The row of a built model (by its ``name``)."""
    name = getattr(model, "name", None)
    if name not in MODELS:
        raise InputError(f"{type(model).__name__} is not a registered model (name {name!r})")
    return MODELS[name]


def make(name: str, case, family: str | None = None, **options):
    """The model ``name`` of ``case`` built by its row's factory; an option the row does not
    take is refused (:class:`ujoint.options.UnknownOption`)."""
    from . import options as opts

    spec = get(name)
    if family is not None and spec.family != family:
        raise InputError(f"model {name!r} is not a {family} model; {family} models: "
                         f"{', '.join(names(family=family, aliases=True))}")
    opts.check(f"model {spec.name}", options, spec.options())
    return spec.factory_callable()(case, **spec.fixed, **options)


# ---- the rows ---------------------------------------------------------------------------
_BRANCH = "reduced_models.steady:branch"
_LINEAR = {"frequencies": "reduced_models.frequencies:natural_frequencies",
           "floquet": "reduced_models.multipliers:multipliers",
           "zones": "reduced_models.stability:zones",
           "chart": "reduced_models.stability:chart",
           "flutter": "reduced_models.flutter:pair_flutter_boundary",
           "simulate": "reduced_models.response:simulate", "continue": _BRANCH,
           "campbell": "reduced_models.campbell:campbell_diagram"}
_ORBIT = {"floquet": "reduced_models.orbit:orbit_multipliers",
          "simulate": "reduced_models.response:simulate", "continue": _BRANCH,
          "attractor": "reduced_models.steady:attractor",
          "replay": "reduced_models.steady:replay"}
_EXUDYN = {"frequencies": "multibody.frequencies:natural_frequencies",
           "floquet": "multibody.floquet:period_map",
           "zones": "multibody.floquet:zones",
           "simulate": "multibody.simulate:simulate",
           "continue": "multibody.steady:branch", "attractor": "multibody.steady:attractor",
           "replay": "multibody.steady:replay"}
_REDUCED_VALIDITY = "reduced_models.validity:describe"
_ENGINES = ("hill", "dop853")  # reduced_models.stability.METHODS beside the default
_SHOOTING = "its period map about its periodic steady motion (shooting)"
_PERTURBED = "perturbed runs of one period (multibody/floquet.py)"

register(ModelSpec(
    RIGID_LINEAR, REDUCED, "reduced_models.rigid:RigidLinear",
    "rigid shaft, linear (eq 21)", _LINEAR, aliases=(RIGID_ALIAS,), methods=_ENGINES,
    start="reduced_models.rigid:start_state", validity=_REDUCED_VALIDITY))
register(ModelSpec(
    RIGID_NONLINEAR, REDUCED, "reduced_models.rigid:RigidNonlinear",
    "rigid shaft, non-linear (eqs 19-20)", _ORBIT, multipliers_from=_SHOOTING,
    start="reduced_models.rigid:start_state", validity=_REDUCED_VALIDITY))
register(ModelSpec(
    RIGID_EXACT, REDUCED, "reduced_models.hooke_exact:RigidExactHooke",
    "rigid shaft on an exact Hooke joint (every load and bearing law)", _ORBIT,
    multipliers_from=_SHOOTING,
    start="reduced_models.hooke_exact:start_state", validity=_REDUCED_VALIDITY))
register(ModelSpec(
    FLEXIBLE, REDUCED, "reduced_models.flexible:FlexibleLinear",
    "flexible shaft, Galerkin (eq 31)", _LINEAR, flags={"terms": "terms"}, methods=_ENGINES,
    reads=("torque_form", "material_damping_ratio"),
    start="reduced_models.flexible:start_state", validity=_REDUCED_VALIDITY))
register(ModelSpec(
    FE, REDUCED, "reduced_models.fe:FiniteElementShaft",
    "flexible shaft, Hermite finite elements", {k: v for k, v in _LINEAR.items() if k != "simulate"},
    flags={"elements": "elements", "modes": "modes", "end": "end"}, methods=_ENGINES,
    reads=("material_damping_ratio",), validity=_REDUCED_VALIDITY))
register(ModelSpec(
    EXUDYN_RIGID, MULTIBODY, "multibody.model:ExudynModel",
    "Exudyn: rigid shaft on a cardan cross", _EXUDYN, fixed={"shaft": "rigid"},
    refuses=("elements",), flags={"beam_theory": "beam_theory"}, multipliers_from=_PERTURBED,
    start="multibody.model:start_state", validity="reduced_models.validity:describe_rigid_shaft",
    frequency_reference=(RIGID_LINEAR, 2, {}, {})))
register(ModelSpec(
    EXUDYN_BEAM, MULTIBODY, "multibody.model:ExudynModel",
    "Exudyn: geometrically exact beam on a cardan cross", _EXUDYN, fixed={"shaft": "beam"},
    flags={"elements": "elements", "end": "end", "beam_theory": "beam_theory"},
    analysis_flags={"modes": ("floquet", "zones")}, reads=("material_damping_ratio",),
    multipliers_from=_PERTURBED,
    start="multibody.model:start_state", validity="multibody.validity:describe_model",
    # the beam in its Rayleigh limit against the Rayleigh Galerkin model (64 el: +0.035 %)
    frequency_reference=(FLEXIBLE, 4, {"elements": 64, "beam_theory": "rayleigh"},
                         {"terms": 4})))
register(ModelSpec(
    TORSION, REDUCED, "reduced_models.torsion:TorsionLinear",
    "driveline torsion, linear: lumped inertias and shaft springs through the Hooke joints",
    {k: _LINEAR[k] for k in ("frequencies", "floquet", "zones", "chart")}, methods=_ENGINES,
    flags={"segments": "segments"}, validity="reduced_models.torsion:validity",
    machine=DRIVELINE))
register(ModelSpec(
    TORSION_EXACT, REDUCED, "reduced_models.torsion_exact:TorsionExact",
    "driveline torsion, non-linear: the lumped chain with exact joints, about its steady motion",
    {"floquet": "reduced_models.torsion_exact:multipliers",
     "zones": "reduced_models.torsion_exact:zones"}, multipliers_from=_SHOOTING,
    flags={"segments": "segments"}, machine=DRIVELINE))
register(ModelSpec(
    EXUDYN_TORSION, MULTIBODY, "multibody.driveline:ExudynTorsion",
    "Exudyn: a driveline's torsion, bodies on revolute joints and cardan crosses",
    {"floquet": "multibody.driveline:period_map", "zones": "multibody.driveline:zones"},
    flags={"segments": "segments"}, multipliers_from=_PERTURBED, machine=DRIVELINE))
register(ModelSpec(
    LATERAL, REDUCED, "reduced_models.driveline_lateral:DrivelineLateral",
    "driveline: the intermediate shafts bending between their crosses (FE), coupled to the "
    "torsion through the joints", {k: _LINEAR[k] for k in ("frequencies", "floquet", "zones", "chart")},
    methods=_ENGINES, flags={"segments": "segments", "elements": "elements", "modes": "modes"},
    machine=DRIVELINE))
register(ModelSpec(
    EXUDYN_LATERAL, MULTIBODY, "multibody.driveline_lateral:ExudynLateral",
    "Exudyn: a driveline whose intermediate shafts bend, beams between cardan crosses",
    {"floquet": "multibody.driveline_lateral:multipliers"},
    flags={"segments": "segments", "elements": "elements"},
    multipliers_from="one long run strobed once a period (multibody/driveline_lateral.py)",
    machine=DRIVELINE))
