"""The ``ujoint`` command line.

Every user error (bad case file, bad argument, a solver that fails) ends in one line on
stderr and exit status 2; ``--json`` prints exactly one JSON document on stdout.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import sys
import warnings
from pathlib import Path

import numpy as np

from .cases import (
    BEARING_LAWS,
    DRIVERS,
    JOINT_LIMIT_DEG,
    LOAD_LAWS,
    LOAD_TYPES,
    TORQUE_FORMS,
    TORSIONS,
    builtin_names,
    joint_angle_ok,
    load_case,
)
from .errors import InputError, UjointError

# reduced_models.stability.METHODS, spelled out so that a command does not pay the engines'
# import (1.2 s) before parsing; tests/test_cli.py pins the two equal
METHODS = ("monodromy", "hill", "dop853")


class _Parser(argparse.ArgumentParser):
    def __init__(self, *args, **kwargs):
        # no abbreviations: a flag that was renamed must not be read as a prefix of another
        super().__init__(*args, **{"allow_abbrev": False, **kwargs})
        # a negative number in any form (-1e-4, -.5, -2.) and a value like -1:0.002:5 (a
        # range from a negative number) are values, not flags: they then get their own error
        # ("gamma must be finite and >= 0") instead of "expected one argument"
        self._negative_number_matcher = re.compile(
            r"^-(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?$|^-[\d.eE+-]*[:,]|^-(inf|nan)$", re.I)

    def error(self, message):  # one line, exit 2, no usage dump
        sys.stderr.write(f"ujoint: error: {message}\n")
        raise SystemExit(2)


def parse_range(text: str, name: str = "range"):
    """``A:B:N`` -> N points from A to B inclusive (N >= 1; N = 1 needs A == B)."""
    parts = text.split(":")
    if len(parts) != 3:
        raise InputError(f"--{name} must be A:B:N, got {text!r}")
    try:
        a, b = float(parts[0]), float(parts[1])
        n = int(parts[2])
    except ValueError:
        raise InputError(f"--{name} must be A:B:N with numbers A, B and an integer N, got {text!r}") from None
    if not (math.isfinite(a) and math.isfinite(b)):
        raise InputError(f"--{name}: A and B must be finite, got {text!r}")
    if n < 1 or n > 100_000:
        raise InputError(f"--{name}: N must lie in 1..100000, got {n}")
    if b < a or (n == 1 and a != b):
        raise InputError(f"--{name}: need A <= B (and A == B when N = 1), got {text!r}")
    return np.linspace(a, b, n)


def _number(name, strict):
    """argparse type: a finite number, > 0 when ``strict`` else >= 0."""
    bound = "> 0" if strict else ">= 0"

    def conv(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be a number, got {text!r}") from None
        if not math.isfinite(v) or v < 0 or (strict and v == 0):
            raise argparse.ArgumentTypeError(f"{name} must be finite and {bound}, got {text!r}")
        return v
    return conv


def _positive(name):
    return _number(name, strict=True)


def _non_negative(name):
    return _number(name, strict=False)


def _integer(name, lo, hi, step=1, why=""):
    """argparse type: an integer in lo..hi that is a multiple of ``step``."""
    what = f"a multiple of {step} in {lo}..{hi}" if step > 1 else f"an integer in {lo}..{hi}"

    def conv(text):
        try:
            n = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{name} must be an integer, got {text!r}") from None
        if not lo <= n <= hi or n % step:
            raise argparse.ArgumentTypeError(f"{name} must be {what}{why}, got {n}")
        return n
    return conv


_terms = _integer("terms", 1, 40)
_workers = _integer("workers", 1, 1024)
_scan = _integer("scan", 3, 1_000_000)
_elements = _integer("elements", 2, 512, 2, " (a node at mid-span)")
_mode_count = _integer("modes", 1, 2000)


def _modes(text):
    """--modes: an integer, or (fe) converged / all."""
    if text in ("converged", "all"):
        return text
    return _mode_count(text)


_steps = _integer("steps-per-rev", 64, 100_000, 64, " (output is 64 samples per revolution)")


def _address(text):
    if "://" not in text or len(text.split("://", 1)[1]) < 1:
        raise argparse.ArgumentTypeError(f"scheduler must be an address like tcp://HOST:PORT, "
                                         f"got {text!r}")
    return text


def _pair(text):
    try:
        a, b = (float(x) for x in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected two numbers 'A,B', got {text!r}") from None
    if not (math.isfinite(a) and math.isfinite(b)):
        raise argparse.ArgumentTypeError(f"values must be finite, got {text!r}")
    return a, b


# arguments that change how a command runs or where it writes, not what it computes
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
            "idealization": {k: getattr(case, k) for k in
                             ("driver", "load_law", "load", "bearing_law", "torsion", "torque_form")
                             if hasattr(case, k)},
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


def _case(args):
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
    from .cases import gamma_problem, nu_problem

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


from multibody.model import MODEL_NAMES as EXUDYN_MODELS  # noqa: E402 (cheap: no Exudyn yet)

LINEAR_MODELS = ("rigid", "flexible", "fe")
# non-linear reduced models whose multipliers come from their periodic steady motion
ORBIT_MODELS = ("rigid-nonlinear", "rigid-exact")


# model flags and the models they apply to (anything else refuses them)
_MODEL_FLAGS = {"elements": (EXUDYN_MODELS + ("fe",), "the Exudyn models and fe"),
                "modes": (("fe", "exudyn-beam"), "fe and exudyn-beam (floquet, zones)"),
                "terms": (("flexible",), "flexible (Galerkin terms per plane)"),
                "end": (("fe", "exudyn-beam"), "fe and exudyn-beam"),
                "beam_theory": (EXUDYN_MODELS, "the Exudyn models"),
                # case overrides that only some models read: elsewhere they would do nothing
                "torque_form": (("flexible",), "flexible (the span torque of eqs 23-24; the "
                                "other shafts' torque follows from their own physics)"),
                "material_damping": (("flexible", "fe", "exudyn-beam"),
                                     "the flexible shafts (flexible, fe, exudyn-beam)")}


def _model(args, case, allowed):
    if args.model not in allowed:
        raise InputError(f"--model must be one of {', '.join(allowed)}, got {args.model!r}")
    for flag, (models, where) in _MODEL_FLAGS.items():
        if getattr(args, flag, None) is not None and args.model not in models:
            raise InputError(f"--{flag.replace('_', '-')} applies to {where} only, "
                             f"not --model {args.model}")
    if isinstance(getattr(args, "modes", None), str) and args.model != "fe":
        raise InputError(f"--modes {args.modes} applies to fe; exudyn-beam takes a number of "
                         "lateral modes")
    if (getattr(args, "modes", None) is not None and args.model == "exudyn-beam"
            and args.command not in ("floquet", "zones")):
        raise InputError(f"--modes applies to exudyn-beam in floquet and zones only (the "
                         f"lateral modes of its period map), not in {args.command}")
    if args.model in EXUDYN_MODELS:
        from multibody import make_model as make_multibody

        options = {k: getattr(args, k) for k in ("end", "beam_theory")
                   if getattr(args, k, None) is not None}
        return make_multibody(args.model, case, elements=args.elements, **options)
    from reduced_models import make_model

    if args.model == "fe":
        options = {k: getattr(args, k) for k in ("elements", "modes", "end")
                   if getattr(args, k, None) is not None}
        return make_model("fe", case, **options)
    return make_model(args.model, case, terms=3 if args.terms is None else args.terms)


# ---------------------------------------------------------------------------------------
def cmd_cases(args):
    rows = []
    for name in builtin_names():
        c = load_case(name)
        rows.append({"name": name, "title": c.name, "description": c.description,
                     "omega0_rad_s": c.omega0})
    _emit(args, {"cases": rows},
          [f"{r['name']:<11} {r['description']} (Omega0 = {r['omega0_rad_s']:.1f} rad/s)" for r in rows])


def cmd_frequencies(args):
    case = _case(args)
    model = _model(args, case, LINEAR_MODELS + EXUDYN_MODELS)
    if args.model in EXUDYN_MODELS:
        from multibody.frequencies import natural_frequencies
    else:
        from reduced_models.frequencies import natural_frequencies
    r = natural_frequencies(model, args.nu)
    valid, valid_line = _validity(args, case, model, max(0, len(r.nu_n) // 2 - 1))
    payload = {**r.to_dict(), "model": args.model, "validity": valid}
    # the Exudyn models name each mode's plane (at rest every mode is planar)
    kinds = r.extras.get("kind") or r.whirl
    _emit(args, payload, [f"{case.name}, {args.model}, nu = {args.nu:g}:"] + [
        f"  nu_n = {f:.6f}  ({case.rpm(f):8.1f} rpm)  {w:<8}  zeta = {z:.2e}"
        for f, w, z in zip(r.nu_n, kinds, r.damping_ratio)] + [
        f"  overdamped (no oscillation, no nu_n): the mode of undamped nu_n = "
        f"{o['undamped_nu_n']:.6f} ({case.rpm(o['undamped_nu_n']):.1f} rpm)"
        + (f", real exponents {o['exponents'][0]:.4g}, {o['exponents'][1]:.4g} per Omega0 t"
           if "exponents" in o else "") for o in r.extras.get("overdamped", [])] + [valid_line])


def _validity(args, case, model, bending_pairs=None):
    """(dict, line) saying whether the model describes the case's shaft, with the number that
    decides (reduced_models/validity.py, multibody/validity.py); ``bending_pairs``: the beam's
    pairs the result rests on."""
    if args.model == "exudyn-beam":
        from multibody.validity import describe

        ok, text = describe(model.elements, 2 if bending_pairs is None else bending_pairs)
        d = {"model": args.model, "valid": ok, "reason": text}
    else:
        from reduced_models.validity import rigid_validity, validity

        v = (validity(model) if args.model in LINEAR_MODELS
             else rigid_validity(case, args.model))
        d, text = v.to_dict(), v.reason
    return d, f"  validity: {text}"


def _refined(args, case, model):
    """The same model with more coordinates, to see which pairs' thresholds are converged:
    flexible N + 2 terms, the FE shaft with twice the elements (same modes kept), or None
    (the rigid model has one pair and nothing to refine)."""
    from reduced_models import make_model

    if args.model == "flexible":
        return make_model("flexible", case, terms=model.terms + 2)
    if args.model == "fe":
        opts = {"elements": 2 * model.elements}
        if model.mode_choice == "given":
            opts["modes"] = model.modes
        else:
            opts["modes"] = model.mode_choice
        return make_model("fe", case, **opts)
    return None


FLUTTER_CONVERGED = 0.01  # relative change of a pair's threshold with the refined model


def cmd_flutter(args):
    from reduced_models.flutter import pair_flutter_boundary

    case = _case(args)
    model = _model(args, case, LINEAR_MODELS)
    nus = parse_range(args.nu, "nu") if args.nu else np.linspace(case.nu_max / 20, case.nu_max, 20)
    if np.any(nus <= 0):
        raise InputError(f"--nu values must be > 0, got {args.nu!r}")
    r = pair_flutter_boundary(model, nus, gamma_max=args.gamma_max)
    refined = _refined(args, case, model)
    rr = None if refined is None else pair_flutter_boundary(refined, nus, gamma_max=args.gamma_max)
    pairs = r.to_dict()["pairs"]
    for row in pairs:
        p, t = row["pair"], row["threshold"]
        if rr is None:
            row["converged"] = None
            continue
        t2 = rr.threshold()[p] if p < len(rr.threshold()) else math.nan
        row["refined_threshold"] = float(t2) if np.isfinite(t2) else None
        row["converged"] = bool((t is None and not np.isfinite(t2)) or (
            t is not None and np.isfinite(t2) and abs(t2 / t - 1) <= FLUTTER_CONVERGED))
    overall = np.min(r.gamma_f, axis=1)
    onset = r.onset()
    inside = nus <= case.nu_max
    outside = bool(np.all(overall[inside] > case.gamma_max))
    payload = {"case": case.name, "model": args.model, "nu": nus.tolist(),
               "gamma_f": [float(g) if np.isfinite(g) else None for g in overall],
               "pairs": pairs, "onset": onset,
               "limit": r.to_dict()["limit"], "refined_model": None if refined is None else
               getattr(refined, "terms", None) or f"{refined.elements} elements",
               "outside_practical_box": outside,
               "box": {"nu_max": case.nu_max, "gamma_max": case.gamma_max},
               "idealization": case.idealization.as_dict()}

    def g_txt(g):
        return "none" if g is None else f"{g:.4g} ({case.torque(g):.3g} N m)"

    from reduced_models.validity import validity

    valid = validity(model)
    status = {p.pair: p for p in valid.pairs}
    for row in pairs:
        v = status.get(row["pair"])
        row["validity"] = None if v is None else v.describe()
    payload["validity"] = valid.to_dict()
    lines = [f"{case.name}, {args.model}: flutter onset per mode pair (eqs 35-37), "
             f"nu = {nus[0]:g}..{nus[-1]:g}; {case.idealization.describe()}",
             f"  validity: {valid.reason}"]
    for row in pairs:
        name = "bearing pair" if row["pair"] == 0 else f"bending pair {row['pair']}"
        nun = "/".join(f"{x:.4g}" for x in row["nu_n"] if x is not None)
        conv = "" if row["converged"] is None else (
            "  threshold converged" if row["converged"] else
            f"  threshold NOT converged (refined: {g_txt(row.get('refined_threshold'))})")
        at = "" if row["at_nu"] is None else f" at nu = {row['at_nu']:.4g}"
        why = "" if row["validity"] in (None, "valid") else f"; {row['validity']}"
        lines.append(f"  {name:<15} nu_n {nun:<16} Gamma_f = {g_txt(row['threshold'])}{at}"
                     f"{conv}{why}")
    if onset["gamma"] is not None:
        top = onset["pair"] == len(pairs) - 1 and len(pairs) > 1
        lines.append(f"  onset: Gamma = {g_txt(onset['gamma'])}, set by pair {onset['pair']} "
                     f"at nu = {onset['nu']:.4g}" + (
                         " -- the highest pair kept: the onset depends on the number of "
                         "pairs" + (" (each pair's threshold is converged on its own)"
                                    if pairs[onset["pair"]]["converged"] else "")
                         if top else ""))
        payload["onset"]["set_by_highest_pair_kept"] = top
    ok_pairs = valid.valid_pairs() if valid.pairs else None
    if ok_pairs is not None and len(ok_pairs) < len(pairs):
        ov = r.onset(ok_pairs)
        payload["onset_valid_pairs"] = {**ov, "pairs": ok_pairs}
        lines.append(f"  onset over the valid pairs ({', '.join(map(str, ok_pairs))}): " + (
            f"Gamma = {g_txt(ov['gamma'])}, set by pair {ov['pair']} at nu = {ov['nu']:.4g}"
            if ov["gamma"] is not None else "none below --gamma-max"))
    lim = payload["limit"]
    if lim is None:
        lines.append("  no limit as the pairs grow (material damping or a conservative load: "
                     "higher pairs flutter later)")
    else:
        lowest = min((row["threshold"] for row in pairs if row["threshold"] is not None),
                     default=None)
        falls = lowest is not None and lowest < (1.0 - FLUTTER_CONVERGED) * lim
        payload["limit_holds"] = not falls
        lines.append(f"  closed-form onset of high pairs (Euler-Bernoulli, bearing dampers only): "
                     f"Gamma = {g_txt(lim)}" + (
                         "; rotary inertia puts this model's pairs below it (lowest "
                         f"{g_txt(lowest)}), and their thresholds keep falling with the order"
                         if falls else "; the pairs' onset tends to it as their number grows"))
    lines.append(f"  outside practical box: {outside}")
    if args.out:
        from .paths import npz_bytes, write_outputs
        from .plotting import figure_bytes

        write_outputs(args.out, {"flutter.npz": npz_bytes(_stamped(args, r).save),
                                 "flutter.png": figure_bytes(r.plot(), provenance=_provenance(args))},
                      f"the flutter boundary of {case.name}, {args.model}")
    _emit(args, payload, lines)


def _simulate_multibody(args, model):
    from multibody.simulate import check_run_length, default_settings, simulate

    if args.stations:
        raise InputError("--stations is not available for the Exudyn models "
                         "(outputs at Z = 0.5 and 1)")
    if args.rtol is not None:
        raise InputError("--rtol applies to the reduced models; the Exudyn models take "
                         "--steps-per-rev")
    changes = _step_changes(args)
    initial = np.radians(args.initial_deg) if args.initial_deg is not None else (0.0, 0.0)
    settings = default_settings(model, args.nu, **changes)
    # refuse a run of days (steps per revolution grow as 1 / nu) before building anything
    check_run_length(model, settings, args.revolutions,
                     "raise --nu, lower --revolutions or set a smaller --steps-per-rev")
    return simulate(model, args.nu, args.gamma, args.revolutions, initial=tuple(initial),
                    settings=settings)


def cmd_simulate(args):
    from reduced_models.response import simulate

    case = _case(args)
    model = _model(args, case, ("rigid-linear", "rigid-nonlinear", "rigid-exact", "flexible")
                   + EXUDYN_MODELS)
    if args.model in EXUDYN_MODELS:
        _finish_simulate(args, case, _simulate_multibody(args, model))
        return
    _exudyn_only(args, "; the reduced models take --rtol")
    x0 = np.zeros(2 * model.n_dof)
    if args.initial_deg is not None:
        g0, b0 = np.radians(args.initial_deg)
        if args.model == "flexible":  # rigid-like start: first function in each plane
            x0[0], x0[model.terms] = b0, -g0
        elif args.model == "rigid-exact":  # joint angles of that bearing-end position
            x0 = model.from_bearing_angles(g0, b0)
        else:
            x0[0], x0[1] = g0, b0
    stations = tuple(args.stations) if args.stations else (0.5, 1.0)
    r = simulate(model, args.nu, args.gamma, args.revolutions, x0,
                 rtol=1e-8 if args.rtol is None else args.rtol, stations=stations)
    _finish_simulate(args, case, r)


def _finish_simulate(args, case, r):
    from .paths import npz_bytes, write_outputs
    from .plotting import figure_bytes

    summary = r.summary()
    if args.out:
        stem = f"{case.name}_{args.model}_nu{args.nu:g}_G{args.gamma:g}"
        # a long run: if --out fails now, the files are rescued in the temp folder
        write_outputs(args.out, {f"{stem}.npz": npz_bytes(_stamped(args, r).save),
                                 f"{stem}.png": figure_bytes(r.plot(), provenance=_provenance(args))},
                      f"the {args.revolutions:g}-revolution run of {case.name}, {args.model} "
                      f"at nu = {args.nu:g}, Gamma = {args.gamma:g}")
        summary["files"] = [f"{stem}.npz", f"{stem}.png"]
    _emit(args, summary, [f"{k}: {v:.6g}" if isinstance(v, float) else f"{k}: {v}"
                          for k, v in summary.items()])


def _exudyn_only(args, hint=""):
    """Refuse the Exudyn models' step flags for a reduced model."""
    for flag in ("steps_per_rev", "newton_atol"):
        if getattr(args, flag, None) is not None:
            raise InputError(f"--{flag.replace('_', '-')} applies to the Exudyn models, not "
                             f"{args.model}{hint}")


def _step_changes(args) -> dict:
    """StepSettings fields the flags change (Exudyn models)."""
    return {k: getattr(args, k) for k in ("steps_per_rev", "newton_atol")
            if getattr(args, k, None) is not None}


def _multibody_floquet_options(args):
    """period_map options from the flags (the Exudyn models have one method: perturbed runs)."""
    if args.method != "monodromy":
        raise InputError(f"--method {args.method} applies to the reduced models; the Exudyn "
                         "models' multipliers come from perturbed runs of one period")
    out = {"n_modes": args.modes} if getattr(args, "modes", None) is not None else {}
    if _step_changes(args):
        out["settings"] = _step_changes(args)
    return out


def cmd_floquet(args):
    case = _case(args)
    model = _model(args, case, LINEAR_MODELS + ORBIT_MODELS + EXUDYN_MODELS)
    if args.model not in EXUDYN_MODELS:
        _exudyn_only(args)
    if args.model in EXUDYN_MODELS:
        from multibody.floquet import period_map

        r = period_map(model, args.nu, args.gamma, **_multibody_floquet_options(args))
    elif args.model in ORBIT_MODELS:
        from reduced_models.orbit import orbit_multipliers

        if args.method != "monodromy":
            raise InputError(f"--method {args.method} applies to the linear models; "
                             f"{args.model}'s multipliers come from its period map about its "
                             "steady motion (shooting)")
        r = orbit_multipliers(model, args.nu, args.gamma)
    else:
        from reduced_models.multipliers import multipliers

        r = multipliers(model, args.nu, args.gamma,
                        method="hill" if args.method == "hill" else "dop853")
    d = r.to_dict()
    # the rigid spans have no torque form; the beam's torque is the physics itself
    form = None if args.model in ("rigid",) + ORBIT_MODELS + EXUDYN_MODELS else case.torque_form
    valid, valid_line = _validity(args, case, model, (
        max(0, r.settings.get("n_modes", 6) // 2 - 1) if args.model == "exudyn-beam" else None))
    payload = {**d, "model": args.model, "load_type": case.load, "torque_form": form,
               "idealization": case.idealization.as_dict(), "validity": valid}
    lines = [f"{case.name}, {args.model}, nu = {args.nu:g}, Gamma = {args.gamma:g} "
             f"({case.torque(args.gamma):.4g} N m): spectral radius {r.spectral_radius:.8f} "
             f"(error estimate {r.error_estimate:.1e})",
             f"  idealization: {case.idealization.describe()}", valid_line]
    if args.model in ORBIT_MODELS:
        st = r.settings
        lines.append(f"  steady motion: largest bearing-end angle {st['orbit_deg']:.4g} deg, "
                     f"period residual {st['periodicity']:.1e}, {st['newton_steps']} Newton steps")
    if args.model in EXUDYN_MODELS:
        st = r.settings
        lines.append(f"  {st['runs']} runs of one period, {st['steps_per_rev']} steps/rev, "
                     f"{st['n_modes']} lateral modes"
                     + (f", {100 * st['outside']:.2g} % of the motion outside them"
                        if args.model == "exudyn-beam" else "")
                     + f"; steady motion {1e3 * st['orbit_m']:.3g} mm off the axis (modal "
                     f"displacement at 1/8 rev), period residual {st['periodicity']:.1e}; "
                     f"{st['wall_seconds']:.1f} s")
    lines += [f"  |sigma| = {m['modulus']:.8f}  {m['growth_per_revolution']:+.5f} /rev  "
              f"{m['growth_per_second']:+.5f} /s  " + (
                  f"mode nu_n = {m['mode_nu_n']:.5f} ({100 * m['mode_share']:.0f} %)"
                  if m["mode_nu_n"] is not None else "(Hill: no eigenvectors)")
              for m in d["multipliers"]]
    _emit(args, payload, lines)


def _span(text, name):
    """``A:B`` -> (A, B) with 0 < A < B."""
    parts = text.split(":")
    try:
        a, b = (float(x) for x in parts)
    except ValueError:
        raise InputError(f"--{name} must be A:B with numbers, got {text!r}") from None
    if not (math.isfinite(a) and math.isfinite(b) and 0 < a < b):
        raise InputError(f"--{name}: need 0 < A < B, got {text!r}")
    return a, b


def cmd_zones(args):
    case = _case(args)
    model = _model(args, case, LINEAR_MODELS + EXUDYN_MODELS)
    if args.model not in EXUDYN_MODELS:
        _exudyn_only(args)
    lo, hi = _span(args.nu, "nu")
    if args.model in EXUDYN_MODELS:
        from multibody.floquet import zones

        z = zones(model, args.gamma, lo, hi, n_scan=args.scan or 41,
                  **_multibody_floquet_options(args))
    else:
        from comparisons.paper import name_zones
        from reduced_models.stability import zones

        z = zones(model, args.gamma, lo, hi, n_scan=args.scan or 2001, method=args.method)
        z.intervals = name_zones(case, z.intervals)
    payload = {**z.to_dict(), "case": case.name, "model": args.model}
    lines = [f"{case.name}, {args.model}, Gamma = {args.gamma:g} ({case.torque(args.gamma):.4g} N m): "
             f"unstable intervals in nu = {lo:g}..{hi:g} (scan step {z.scan_step:.2e})"] + [
        f"  {iv['label']:<28} nu = {iv['nu_lo']:.5f} .. {iv['nu_hi']:.5f}   width {iv['width_rpm']:7.2f} rpm"
        for iv in z.intervals]
    _emit(args, payload, lines)


def cmd_chart(args):
    from reduced_models.stability import chart

    from .paths import npz_bytes, write_outputs
    from .plotting import figure_bytes

    case = _case(args)
    model = _model(args, case, LINEAR_MODELS)
    nus, gammas = parse_range(args.nu, "nu"), parse_range(args.gamma, "gamma")
    if np.any(nus <= 0) or np.any(gammas < 0):
        raise InputError("--nu values must be > 0 and --gamma values >= 0")
    from comparisons.paper import name_chart

    from . import sweep

    with sweep.recorded() as stats:
        ch = name_chart(case, chart(model, nus, gammas, method=args.method))
    out = Path(args.out)
    stem = f"chart_{case.name}_{args.model}"
    # a sweep's worth of work: if --out fails now, the files are rescued in the temp folder
    write_outputs(out, {f"{stem}.npz": npz_bytes(_stamped(args, ch).save),
                        f"{stem}.png": figure_bytes(ch.plot(), provenance=_provenance(args))},
                  f"the {len(nus)} x {len(gammas)} chart of {case.name}, {args.model}")
    # the summary keys only: the grid itself is in the .npz (ChartResult.load reads it)
    payload = {**{k: v for k, v in ch.to_dict().items() if k != "fields"},
               "case": case.name, "model": args.model,
               "files": [f"{stem}.npz", f"{stem}.png"],
               "sweep": sweep.summarize(stats)}
    _emit(args, payload, [f"wrote {out / stem}.npz and .png: {len(nus)} x {len(gammas)} points, "
                          f"unstable fraction {payload['unstable_fraction']:.3f}, "
                          f"error estimate {ch.error_estimate:.1e}, Liouville max {ch.liouville_max:.1e}"])


def _progress_lines(args):
    """One line per part or check, start and end, on a terminal or not (CI logs, tee,
    nohup: a long run must not be silent); ``--quiet`` silences them. Bars stay
    terminal-only."""
    if args.quiet:
        return lambda text: None
    return lambda text: print(text, flush=True)


def cmd_reproduce(args):
    from comparisons.reproduce import run

    case = _case(args)
    res = run(case, Path(args.out), revolutions=args.revolutions, progress=_progress_lines(args))
    print(f"wrote {Path(args.out) / 'report.md'} and {Path(args.out) / 'results.json'}"
          f" ({len(res) - 2} parts)")


def cmd_validate(args):
    from comparisons.validate import plan, run_suite

    cases = [load_case(c) for c in (args.case or ["lab"])]
    plan(cases, args.only)  # unknown names and an empty plan fail before any work
    res = run_suite(cases, Path(args.out), quick=args.quick, only=args.only,
                    progress=_progress_lines(args))
    failed = [f"{r.name} ({r.case})" for r in res if r.failed]
    ran = [r for r in res if r.status != "not applicable"]
    na = len(res) - len(ran)
    print(f"wrote {Path(args.out) / 'report.md'} and results.json: {len(ran) - len(failed)} of "
          f"{len(ran)} checks passed" + (f" ({na} not applicable)" if na else "")
          + (f"; failed: {', '.join(failed)}" if failed else ""))
    if failed:
        raise SystemExit(1)


# ---------------------------------------------------------------------------------------
def build_parser():
    p = _Parser(prog="ujoint", description="Stability of a shaft driven through a universal joint.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def common(sp, model_choices=None, default_model=None):
        sp.add_argument("--case", default="lab", help="built-in name (lab, automotive) or TOML path")
        sp.add_argument("--json", action="store_true", help="print one JSON document")
        if model_choices:
            sp.add_argument("--model", default=default_model, help=" | ".join(model_choices))
            sp.add_argument("--terms", type=_terms, default=None,
                            help="flexible: Galerkin terms per plane (default 3)")
            if "fe" in model_choices:
                sp.add_argument("--modes", type=_modes, default=None,
                                help="fe: keep the m lowest at-rest modes, 'converged' (the "
                                     "default: those that move by under 0.1 %% when the mesh is "
                                     "doubled) or 'all' (every nodal dof);"
                                     " exudyn-beam (floquet, zones): lateral modes of the "
                                     "period map (default 6)")
            if set(model_choices) & set(EXUDYN_MODELS + ("fe",)):
                sp.add_argument("--elements", type=_elements, default=None,
                                help="beam elements of exudyn-beam (even; default 32) or fe "
                                     "(default 16)")
                sp.add_argument("--beam-theory", choices=("timoshenko", "rayleigh",
                                                          "euler-bernoulli"),
                                help="exudyn-beam: remove shear (rayleigh) or shear and rotary "
                                     "inertia (euler-bernoulli); default timoshenko")
        sp.add_argument("--joint-deg", type=_pair, metavar="ALPHA0,DELTA0",
                        help="override the case's joint angles (degrees)")
        g = sp.add_argument_group("idealization (override the case's [idealization] table; "
                                  "docs/idealization.md)")
        g.add_argument("--driver", choices=DRIVERS, help="driving shaft: constant-speed")
        g.add_argument("--load-law", choices=LOAD_LAWS,
                       help="load torque T_L: driving-torque (eq 18: the driving torque stays "
                            "T0), nominal-power (T0 / p2 of the undeflected joint), constant "
                            "(T0), measured-power (T0 Omega / measured spin)")
        g.add_argument("--load-type", choices=LOAD_TYPES,
                       help="direction of the load torque: follower, axial, semitangential")
        g.add_argument("--bearing-law", choices=BEARING_LAWS,
                       help="bearing forces along the moving axes (eqs 9-12) or the fixed axes")
        g.add_argument("--torsion", choices=TORSIONS, help="the shaft's torsion: rigid (the "
                       "paper) or elastic")
        g.add_argument("--torque-form", choices=TORQUE_FORMS,
                       help="span torque of the flexible models: consistent or paper (eqs "
                            "23-24 as printed); docs/torque.md")
        g.add_argument("--material-damping", type=_non_negative("material damping"),
                       help="shaft material (Kelvin-Voigt) damping ratio at Omega0")
        sp.add_argument("--damping-ratio", type=_non_negative("damping ratio"),
                        help="set bearing dampers for this damping ratio on both rigid modes")

    def method_flag(sp, choices=METHODS, text=None):
        sp.add_argument("--method", choices=choices, default="monodromy",
                        help=text or "Floquet engine: monodromy (decoupled at-rest modes, "
                        "default), hill (Hill's method), dop853 (the fixed-step reference)")

    def sweep_flags(sp):
        g = sp.add_argument_group("sweeps (also settable in the config file, see README)")
        g.add_argument("--workers", type=_workers, help="local worker processes (default: "
                       "every core)")
        g.add_argument("--scheduler", metavar="tcp://HOST:PORT", type=_address,
                       help="run sweeps on this Dask distributed scheduler")
        g.add_argument("--no-cache", action="store_true", help="neither read nor write the "
                       "result cache")
        g.add_argument("--cache-dir", help="result cache (default $UJOINT_CACHE_DIR or "
                       "~/.cache/ujoint)")
        if not any(a.dest == "quiet" for a in sp._actions):
            g.add_argument("--quiet", action="store_true", help="no progress bars")

    def step_flags(sp):
        g = sp.add_argument_group("Exudyn models' time steps (default: chosen per case and speed, "
                                  "docs/multibody.md)")
        g.add_argument("--steps-per-rev", type=_steps, help="time steps per driving revolution")
        g.add_argument("--newton-atol", type=_positive("newton-atol"), metavar="NEWTONS",
                       help="absolute Newton tolerance on the residual forces (N; default "
                            "1e-7 N times the case's force scale J Omega0^2 / l over the "
                            "laboratory shaft's)")

    sp = sub.add_parser("cases", help="list the built-in cases")
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=cmd_cases)

    sp = sub.add_parser("frequencies", help="natural frequencies at Gamma = 0")
    common(sp, LINEAR_MODELS + EXUDYN_MODELS, "rigid")
    sp.add_argument("--nu", type=_non_negative("nu"), default=0.0)
    sp.set_defaults(func=cmd_frequencies)

    sp = sub.add_parser("flutter", help="flutter boundary Gamma_f(nu), eqs 35-37")
    common(sp, LINEAR_MODELS, "rigid")
    sp.add_argument("--nu", metavar="A:B:N")
    sp.add_argument("--gamma-max", type=_positive("gamma-max"), default=1.0)
    sp.add_argument("--out", help="directory for flutter.npz and flutter.png")
    sweep_flags(sp)
    sp.set_defaults(func=cmd_flutter)

    sp = sub.add_parser("simulate", help="direct integration (free and forced response)")
    common(sp, ("rigid-linear", "rigid-nonlinear", "flexible") + EXUDYN_MODELS, "rigid-linear")
    sp.add_argument("--nu", type=_positive("nu"), required=True)
    sp.add_argument("--gamma", type=_non_negative("gamma"), required=True)
    sp.add_argument("--revolutions", type=_positive("revolutions"), required=True)
    sp.add_argument("--initial-deg", type=_pair, metavar="GAMMA,BETA",
                    help="initial bearing-end angles in degrees (default: at rest)")
    sp.add_argument("--stations", type=_non_negative("station"), nargs="+", metavar="Z",
                    help="stations Z = z/l for U, V output (default 0.5 1)")
    sp.add_argument("--end", choices=("bearing", "pinned", "cross"),
                    help="exudyn-beam and fe: the end at z = l on the bearing (default), "
                         "pinned, or (exudyn-beam) held by a second cardan cross to a load "
                         "shaft on a fixed axis")
    sp.add_argument("--rtol", type=_positive("rtol"), help="reduced models (default 1e-8)")
    step_flags(sp)
    sp.add_argument("--out", help="directory for the .npz and the PNG")
    sp.add_argument("--quiet", action="store_true", help="no progress bar")
    sp.set_defaults(func=cmd_simulate)

    sp = sub.add_parser("floquet", help="every Floquet multiplier of one point, with its "
                        "growth and at-rest mode")
    common(sp, LINEAR_MODELS + ORBIT_MODELS + EXUDYN_MODELS, "flexible")
    sp.add_argument("--nu", type=_positive("nu"), required=True)
    sp.add_argument("--gamma", type=_non_negative("gamma"), required=True)
    method_flag(sp, ("monodromy", "hill"), "monodromy matrix (the fixed-step reference "
                    "engine: eigenvectors name the modes) or Hill's method (exponents only); "
                    "the Exudyn models: perturbed runs of one period (multibody/floquet.py)")
    step_flags(sp)
    sweep_flags(sp)
    sp.set_defaults(func=cmd_floquet)

    sp = sub.add_parser("zones", help="unstable intervals in nu at one Gamma (monodromy)")
    common(sp, LINEAR_MODELS + EXUDYN_MODELS, "rigid")
    sp.add_argument("--gamma", type=_non_negative("gamma"), required=True)
    sp.add_argument("--nu", metavar="A:B", required=True)
    sp.add_argument("--scan", type=_scan, default=None, help="scan points before root "
                    "finding (default 2001; the Exudyn models 41, about 0.3 s each for "
                    "exudyn-rigid)")
    method_flag(sp)
    step_flags(sp)
    sweep_flags(sp)
    sp.set_defaults(func=cmd_zones)

    sp = sub.add_parser("chart", help="stability chart over (nu, Gamma) (monodromy)")
    common(sp, LINEAR_MODELS, "rigid")
    sp.add_argument("--nu", metavar="A:B:N", required=True)
    sp.add_argument("--gamma", metavar="A:B:N", required=True)
    sp.add_argument("--out", required=True)
    method_flag(sp)
    sweep_flags(sp)
    sp.set_defaults(func=cmd_chart)

    sp = sub.add_parser("reproduce", help="reduced-model reproduction of the paper, with report")
    sp.add_argument("--case", default="lab")
    sp.add_argument("--out", required=True)
    sp.add_argument("--revolutions", type=_positive("revolutions"), default=1500)
    sp.add_argument("--quiet", action="store_true", help="no progress lines or bars")
    sweep_flags(sp)
    sp.set_defaults(func=cmd_reproduce, joint_deg=None, damping_ratio=None)

    sp = sub.add_parser("validate", help="cross-validation suite: reduced models against Exudyn")
    sp.add_argument("--case", action="append", help="built-in name or TOML path (repeatable; "
                    "default lab)")
    sp.add_argument("--only", action="append", metavar="NAME", help="run only this check "
                    "(repeatable): frequencies, kinematics, growth, zone-edge, nonlinear (or fig15), "
                    "forced, flutter")
    sp.add_argument("--quick", action="store_true", help="CI-sized subset (under 5 minutes)")
    sp.add_argument("--out", required=True)
    sp.add_argument("--quiet", action="store_true", help="no progress lines or bars")
    sweep_flags(sp)
    sp.set_defaults(func=cmd_validate, joint_deg=None, damping_ratio=None)
    return p


def _configure_sweeps(args):
    """Config file, then the command's flags; the CLI caches by default. A named scheduler
    is contacted now, and the cache folder checked writable, so that an address that does
    not answer or a bad folder fails before any work."""
    from . import config, sweep

    from_file = config.read_config()
    settings = {"cache": True, **from_file}
    if getattr(args, "workers", None):
        settings["workers"] = args.workers
    if getattr(args, "scheduler", None):
        settings["scheduler"] = args.scheduler
    if getattr(args, "no_cache", False):
        settings["cache"] = False
    if getattr(args, "cache_dir", None):
        settings["cache_dir"] = args.cache_dir
    if getattr(args, "quiet", False):
        settings["progress"] = False
    config.configure(**settings)
    cfg = config.current()
    if cfg.cache and hasattr(args, "cache_dir"):  # a command that sweeps: its cache folder
        from .cache import resolve_dir

        # named as the user set it: the flag, the config file, else $UJOINT_CACHE_DIR
        what = ("--cache-dir" if getattr(args, "cache_dir", None) else
                f"cache_dir in {config.config_path()}" if from_file.get("cache_dir") else
                "cache_dir setting")
        resolve_dir(cfg.cache_dir, what)
    if cfg.scheduler:
        sweep.dask_client(cfg.scheduler, cfg.connect_timeout)


def main(argv=None) -> int:
    """Run ``ujoint ARGS`` and return the exit status. A reader that closes the pipe early
    (``ujoint ... --json | head -1``) ends the command quietly with status 1, the handling
    Python's documentation gives for SIGPIPE: stdout is flushed here, so that a closed pipe
    raises inside this handler rather than at interpreter exit ("Exception ignored ...
    BrokenPipeError")."""
    import matplotlib

    matplotlib.use("Agg")  # files only; the library leaves the user's backend alone
    try:
        try:
            return _main(argv)
        finally:
            sys.stdout.flush()
    except BrokenPipeError:
        _discard_stdout()
        return 1


def _discard_stdout():
    """Point stdout's file descriptor at the null device, so that Python's last flush of
    what is still buffered does not fail a second time."""
    try:
        fd = sys.stdout.fileno()
    except (AttributeError, OSError, ValueError):  # not a file (a test's StringIO)
        return
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, fd)
    os.close(devnull)


def _main(argv) -> int:
    args = build_parser().parse_args(argv)
    from . import config

    previous = config.current()
    with warnings.catch_warnings():
        _one_line_warnings()
        try:
            _check_output_dirs(args)
            _configure_sweeps(args)
            args.func(args)
        except UjointError as exc:
            sys.stderr.write(f"ujoint: error: {exc}\n")
            return 2
        except KeyboardInterrupt:
            sys.stderr.write("ujoint: interrupted; finished chunks are cached, run the same "
                             "command again to resume\n")
            return 130
        finally:
            config._restore(previous)
    return 0


# argparse dests of folders a command writes into, and how errors name them
_OUTPUT_DIRS = {"out": "--out"}


def _check_output_dirs(args):
    """Every folder the command will write (``--out``) must be, or be creatable as, a
    writable folder: checked before any work, so that a typo costs a second, not a sweep.
    (The cache folder is checked in :func:`_configure_sweeps`, where it is known.)"""
    from .paths import check_writable_dir

    for dest, flag in _OUTPUT_DIRS.items():
        if getattr(args, dest, None) is not None:
            check_writable_dir(getattr(args, dest), flag)


def _one_line_warnings():
    """Inside ``catch_warnings``: warnings meant for the user (a suspicious case, a cache
    that cannot be written) print as ``ujoint: warning: ...``, one line, no file and line
    of the code; every other warning keeps Python's format."""
    from .errors import USER_WARNINGS

    default = warnings.showwarning
    # numerical warnings (overflow, invalid value) of numpy, scipy and the models come from
    # a solve that our own checks then refuse in one line, or from one they accept; printed,
    # they would only put a traceback-like line before the one-line error
    warnings.filterwarnings("ignore", category=RuntimeWarning,
                            module=r"(numpy|scipy|reduced_models|multibody)(\.|$)")
    for category in USER_WARNINGS:
        warnings.simplefilter("default", category)

    def show(message, category, filename, lineno, file=None, line=None):
        if issubclass(category, USER_WARNINGS):
            text = " ".join(str(message).split())
            (file or sys.stderr).write(f"ujoint: warning: {text}\n")
        else:
            default(message, category, filename, lineno, file, line)
    warnings.showwarning = show


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
