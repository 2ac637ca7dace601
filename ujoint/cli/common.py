"""What every command shares: its case, its model, the check of its values, provenance and output."""

from __future__ import annotations

import json
import math

from .. import models
from ..cases import (
    JOINT_LIMIT_DEG,
    joint_angle_ok,
    load_case,
)
from ..errors import InputError

_NOT_SETTINGS = {"command", "func", "case", "out", "json", "quiet", "no_cache", "workers",
                 "scheduler", "cache_dir"}


def _provenance(args) -> dict | None:
    """The case (name, file, digest of every parameter after the command line's changes) and
    every setting given that changes the result, for every output of the command."""
    case = getattr(args, "_case_used", None)
    if case is None:
        return None
    from importlib.metadata import PackageNotFoundError, version

    try:
        ver = version("ujoint")
    except PackageNotFoundError:  # run from a source tree
        ver = "source"
    settings = {"--" + k.replace("_", "-"): (list(v) if isinstance(v, tuple) else v)
                for k, v in sorted(vars(args).items())
                if not k.startswith("_") and k not in _NOT_SETTINGS and v is not None
                and v is not False}
    return {"case": case.name, "case_source": case.source, "case_digest": case.digest,
            "idealization": (case.idealization.as_dict() if hasattr(case, "joints") else
                             {k: getattr(case, k) for k in
                              ("driver", "load_law", "load", "bearing_law", "torsion",
                               "torque_form") if hasattr(case, k)}),
            "command": args.command, "settings": settings, "ujoint": ver}


def _stamped(args, result):
    """``result`` recording the command's provenance (for its .npz / .json)."""
    prov = _provenance(args)
    return result.with_provenance(prov) if prov is not None else result


def _emit(args, payload, text_lines):
    prov = _provenance(args)
    if prov is not None and isinstance(payload, dict) and "provenance" not in payload:
        payload = {**payload, "provenance": prov}
    if getattr(args, "json", False):
        print(json.dumps(payload))
    else:
        print("\n".join(text_lines))


# the flags that change a single-joint case (refused with a driveline model)
_JOINT_ONLY = ("joint_deg", "damping_ratio", "driver", "load_law", "load_type", "bearing_law",
               "torsion", "torque_form", "material_damping")


def _driveline_model(args) -> bool:
    name = getattr(args, "model", None)
    try:
        return name is not None and models.get(name).machine == models.DRIVELINE
    except InputError:
        return False  # an unknown model is refused by _model, naming the choices


def _case(args):
    if _driveline_model(args):
        from ..driveline_case import load_driveline

        for dest in _JOINT_ONLY:
            if getattr(args, dest, None) is not None:
                raise InputError(f"--{dest.replace('_', '-')} changes a single-joint case; "
                                 f"--model {args.model} takes a driveline file, whose fields "
                                 "say it")
        from ..cases import ALIASES, builtin_names

        if args.case in builtin_names() or args.case in ALIASES:
            raise InputError(f"--model {args.model} takes a driveline (a file with [[joint]] "
                             f"tables, or a built-in one); '{args.case}' is a single-joint case")
        case = load_driveline(args.case)
        args._case_used = case
        return case
    case = load_case(args.case)
    if getattr(args, "joint_deg", None) is not None:
        a, d = args.joint_deg
        if not (joint_angle_ok(a) and joint_angle_ok(d)):
            raise InputError(f"--joint-deg angles must lie in (-{JOINT_LIMIT_DEG:g}, "
                             f"{JOINT_LIMIT_DEG:g}), got {a}, {d}")
        case = case.replace(alpha0=math.radians(a), delta0=math.radians(d))
    if getattr(args, "damping_ratio", None) is not None:
        case = case.with_damping_ratio(args.damping_ratio)
    changes = {field: getattr(args, dest) for dest, field in _IDEALIZATION_FLAGS.items()
               if getattr(args, dest, None) is not None}
    if changes:
        case = case.with_idealization(**changes)
        if case.torque_form == "paper" and case.load != "follower":
            raise InputError(f"--torque-form paper (eqs 23-24 as printed) is the paper's "
                             f"follower-load model only, not load {case.load!r}; use "
                             "--torque-form consistent")
    _check_values(args, case)
    args._case_used = case
    return case


# flags holding a torque group or a speed ratio (one value, or an A:B / A:B:N range), checked
# against the case in the user's terms: a torque in N m or a speed in rpm typed as the group
_GAMMA_FLAGS = ("gamma", "gamma_max")
_NU_FLAGS = ("nu",)


def _values_of(value):
    if isinstance(value, str):  # a range A:B or A:B:N, parsed by the command itself
        try:
            parts = [float(x) for x in value.split(":")]
        except ValueError:
            return []
        return parts[:2]
    if isinstance(value, (int, float)):
        return [float(value)]
    return []


def _check_values(args, case):
    from ..cases import gamma_problem, nu_problem

    for dests, problem in ((_GAMMA_FLAGS, gamma_problem), (_NU_FLAGS, nu_problem)):
        for dest in dests:
            for v in _values_of(getattr(args, dest, None)):
                why = problem(case, v) if math.isfinite(v) and v >= 0 else None
                if why:
                    raise InputError(f"--{dest.replace('_', '-')} {why}")


# the idealization flags (every command with --model): argparse dest -> case field
_IDEALIZATION_FLAGS = {"driver": "driver", "load_law": "load_law", "load_type": "load",
                       "bearing_law": "bearing", "torsion": "torsion",
                       "torque_form": "torque_form", "material_damping": "material_damping_ratio"}


def _read_flags() -> dict:
    """The idealization flags (argparse dest -> case field) that only some models read
    (their rows' ``reads``): elsewhere they would do nothing."""
    read = {f for s in models.MODELS.values() for f in s.reads}
    return {dest: f for dest, f in _IDEALIZATION_FLAGS.items() if f in read}


def _takers(flag, command) -> list[str]:
    """Names of the models (of ``command``'s analysis) that take ``flag``."""
    return [s.name for s in models.MODELS.values() if s.supports(command) and _takes(s, flag, command)]


def _takes(spec, flag, command) -> bool:
    read = _read_flags()
    if flag in read:
        return read[flag] in spec.reads
    return flag in spec.flags or command in spec.analysis_flags.get(flag, ())


def declares(spec, flag) -> bool:
    """Whether the row has ``flag`` at all (a factory flag, or an option of an analysis)."""
    return flag in spec.flags or flag in spec.analysis_flags


def model_flags() -> set:
    """Every model flag some row declares (the CLI refuses each where its model lacks it)."""
    return set(_read_flags()) | {f for s in models.MODELS.values()
                                 for f in (*s.flags, *s.analysis_flags)}


def _model(args, case, analysis):
    """The model of ``--model`` for ``analysis`` (the command), built through its registry
    row; a flag the row does not take is refused with the models that do."""
    allowed = models.names(analysis, aliases=True, machine=None)
    if args.model not in allowed:
        raise InputError(f"--model must be one of {', '.join(allowed)}, got {args.model!r}")
    spec = models.get(args.model)
    if hasattr(case, "joints") != (spec.machine == models.DRIVELINE):
        raise InputError(f"--model {spec.name} takes a "
                         f"{'driveline' if spec.machine == models.DRIVELINE else 'single-joint'}"
                         f" case; {case.name} is "
                         f"{'a driveline' if hasattr(case, 'joints') else 'a single-joint case'}")
    for flag in sorted(model_flags()):
        if getattr(args, flag, None) is None or _takes(spec, flag, analysis):
            continue
        name = f"--{flag.replace('_', '-')}"
        own = spec.analysis_flags.get(flag)
        if own:  # the row takes it, in other analyses
            raise InputError(f"{name} applies to {spec.name} in {' and '.join(own)} only, "
                             f"not in {analysis}")
        raise InputError(f"{name} applies to {', '.join(_takers(flag, analysis)) or 'no model'} "
                         f"only, not --model {args.model}")
    if isinstance(getattr(args, "modes", None), str) and "modes" not in spec.flags:
        raise InputError(f"--modes {args.modes} applies to "
                         f"{', '.join(n for n in models.names() if 'modes' in models.get(n).flags)}; "
                         f"{spec.name} takes a number of lateral modes")
    return models.make(spec.name, case, **model_options(args, spec))


def model_options(args, spec) -> dict:
    """The factory options the flags give the model of ``spec``."""
    return {kw: getattr(args, dest) for dest, kw in spec.flags.items()
            if getattr(args, dest, None) is not None}
