"""The commands: one ``cmd_NAME(args)`` each."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .. import models
from ..cases import (
    builtin_names,
    load_case,
)
from ..errors import InputError
from .args import parse_range
from .common import _case, _emit, _model, _provenance, _stamped, model_options


# ---------------------------------------------------------------------------------------
def cmd_cases(args):
    rows = []
    for name in builtin_names():
        c = load_case(name)
        rows.append({"name": name, "title": c.name, "description": c.description,
                     "omega0_rad_s": c.omega0})
    from ..driveline_case import driveline_names, load_driveline

    drivelines = []
    for name in driveline_names():
        d = load_driveline(name)
        drivelines.append({"name": name, "title": d.name, "description": d.description,
                           "joints": len(d.joints)})
    _emit(args, {"cases": rows, "drivelines": drivelines},
          [f"{r['name']:<11} {r['description']} (Omega0 = {r['omega0_rad_s']:.1f} rad/s)" for r in rows]
          + ["drivelines (ujoint kinematics):"]
          + [f"  {r['name']:<22} {r['description']}" for r in drivelines])


def cmd_kinematics(args):
    """Every shaft's exact speed over a driver turn, the output's residual fluctuation and
    its equivalent residual angle, of a driveline or of a single-joint case."""
    from ..driveline_case import describe, kinematics, load_any
    from ..paths import write_outputs
    from ..plotting import figure_bytes

    res = kinematics(load_any(args.case))
    lines = describe(res)
    payload = {k: v for k, v in res.to_dict().items() if k != "fields"}
    if args.out:
        stem = f"kinematics_{res.name}"
        out = write_outputs(Path(args.out), {f"{stem}.json": res.to_json(),
                                             f"{stem}.png": figure_bytes(res.plot())},
                            f"the kinematics of {res.name}")
        payload["files"] = [f"{stem}.json", f"{stem}.png"]
        lines.append(f"wrote {out / stem}.json and .png")
    _emit(args, payload, lines)


def cmd_frequencies(args):
    case = _case(args)
    model = _model(args, case, "frequencies")
    r = models.spec_of(model).analysis("frequencies")(model, args.nu)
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
    decides (the registry row's validity); ``bending_pairs``: the beam's pairs the result
    rests on."""
    d, text = models.spec_of(model).validity_of(model, bending_pairs)
    return d, f"  validity: {text}"


FLUTTER_CONVERGED = 0.01  # relative change of a pair's threshold with the refined model


def cmd_flutter(args):
    case = _case(args)
    model = _model(args, case, "flutter")
    pair_flutter_boundary = models.spec_of(model).analysis("flutter")
    nus = parse_range(args.nu, "nu") if args.nu else np.linspace(case.nu_max / 20, case.nu_max, 20)
    if np.any(nus <= 0):
        raise InputError(f"--nu values must be > 0, got {args.nu!r}")
    r = pair_flutter_boundary(model, nus, gamma_max=args.gamma_max)
    # the same model with more coordinates, to see which pairs' thresholds are converged
    # (the rigid model has one pair and nothing to refine)
    refined = model.refined() if hasattr(model, "refined") else None
    rr = None if refined is None else pair_flutter_boundary(refined, nus, gamma_max=args.gamma_max)
    pairs = [{**p, "nu_n": list(p.nu_n)} for p in r.pair_thresholds()]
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
        from ..paths import npz_bytes, write_outputs
        from ..plotting import figure_bytes

        write_outputs(args.out, {"flutter.npz": npz_bytes(_stamped(args, r).save),
                                 "flutter.png": figure_bytes(r.plot(), provenance=_provenance(args))},
                      f"the flutter boundary of {case.name}, {args.model}")
    _emit(args, payload, lines)


def _simulate_multibody(args, model):
    from multibody.simulate import check_run_length, default_settings

    simulate = models.spec_of(model).analysis("simulate")
    if args.stations:
        raise InputError("--stations is not available for the Exudyn models "
                         "(outputs at Z = 0.5 and 1)")
    if args.rtol is not None:
        raise InputError("--rtol applies to the reduced models; the Exudyn models take "
                         "--steps-per-rev")
    changes = _step_changes(args)
    initial = models.spec_of(model).start_state(model, *(
        np.radians(args.initial_deg) if args.initial_deg is not None else (0.0, 0.0)))
    settings = default_settings(model, args.nu, **changes)
    # refuse a run of days (steps per revolution grow as 1 / nu) before building anything
    check_run_length(model, settings, args.revolutions,
                     "raise --nu, lower --revolutions or set a smaller --steps-per-rev")
    return simulate(model, args.nu, args.gamma, args.revolutions, initial=tuple(initial),
                    settings=settings)


def cmd_simulate(args):
    case = _case(args)
    model = _model(args, case, "simulate")
    spec = models.spec_of(model)
    if spec.multibody:
        _finish_simulate(args, case, _simulate_multibody(args, model))
        return
    _exudyn_only(args, "; the reduced models take --rtol")
    simulate = spec.analysis("simulate")
    # the model's own start for the bearing-end angles (its registry row's mapping)
    x0 = None if args.initial_deg is None else np.asarray(
        spec.start_state(model, *np.radians(args.initial_deg)))
    stations = tuple(args.stations) if args.stations else (0.5, 1.0)
    r = simulate(model, args.nu, args.gamma, args.revolutions, x0,
                 rtol=1e-8 if args.rtol is None else args.rtol, stations=stations)
    _finish_simulate(args, case, r)


def _finish_simulate(args, case, r):
    from ..paths import npz_bytes, write_outputs
    from ..plotting import figure_bytes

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
    """Refuse the multibody family's step flags for a reduced model."""
    for flag in ("steps_per_rev", "newton_atol"):
        if getattr(args, flag, None) is not None:
            raise InputError(f"--{flag.replace('_', '-')} applies to the Exudyn models, not "
                             f"{args.model}{hint}")


def _step_changes(args) -> dict:
    """StepSettings fields the flags change (Exudyn models)."""
    return {k: getattr(args, k) for k in ("steps_per_rev", "newton_atol")
            if getattr(args, k, None) is not None}


def _check_method(args, spec):
    """Refuse a --method the model's Floquet analysis does not have (its row's ``methods``)."""
    if args.method != "monodromy" and args.method not in spec.methods:
        have = [n for n in models.names() if args.method in models.get(n).methods]
        raise InputError(f"--method {args.method} applies to {', '.join(have)}; "
                         f"{spec.name}'s multipliers come from {spec.multipliers_from}")


def _multibody_floquet_options(args):
    """period_map options from the flags (the multibody models have one method: perturbed
    runs)."""
    out = {"n_modes": args.modes} if getattr(args, "modes", None) is not None else {}
    if _step_changes(args):
        out["settings"] = _step_changes(args)
    return out


def cmd_floquet(args):
    case = _case(args)
    model = _model(args, case, "floquet")
    spec = models.spec_of(model)
    _check_method(args, spec)
    floquet = spec.analysis("floquet")
    if spec.multibody:
        r = floquet(model, args.nu, args.gamma, **_multibody_floquet_options(args))
    else:
        _exudyn_only(args)
        # monodromy: the fixed-step reference engine (eigenvectors name the modes)
        options = {"method": "hill" if args.method == "hill" else "dop853"} if spec.methods else {}
        r = floquet(model, args.nu, args.gamma, **options)
    d = r.to_dict()
    # only a model reading the case's torque form has one (the rigid spans have none; the
    # beam's torque is the physics itself)
    form = case.torque_form if "torque_form" in spec.reads else None
    valid, valid_line = _validity(args, case, model, (
        max(0, r.settings.get("n_modes", 6) // 2 - 1) if spec.multibody else None))
    payload = {**d, "model": args.model, "load_type": getattr(case.load, "kind", case.load),
               "torque_form": form,
               "idealization": case.idealization.as_dict(), "validity": valid}
    lines = [f"{case.name}, {args.model}, nu = {args.nu:g}, Gamma = {args.gamma:g} "
             f"({case.torque(args.gamma):.4g} N m): spectral radius {r.spectral_radius:.8f} "
             f"(error estimate {r.error_estimate:.1e})",
             f"  idealization: {case.idealization.describe()}", valid_line]
    if "orbit_deg" in r.settings and spec.machine == models.JOINT:  # about a steady motion
        st = r.settings
        lines.append(f"  steady motion: largest bearing-end angle {st['orbit_deg']:.4g} deg, "
                     f"period residual {st['periodicity']:.1e}, {st['newton_steps']} Newton steps")
    if spec.multibody and "runs" in r.settings:  # the single joint's machine
        st = r.settings
        lines.append(f"  {st['runs']} runs of one period, {st['steps_per_rev']} steps/rev, "
                     f"{st['n_modes']} lateral modes"
                     + (f", {100 * st['outside']:.2g} % of the motion outside them"
                        if "outside" in st else "")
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
    model = _model(args, case, "zones")
    spec = models.spec_of(model)
    zones = spec.analysis("zones")
    lo, hi = _span(args.nu, "nu")
    if spec.multibody:
        _check_method(args, spec)
        z = zones(model, args.gamma, lo, hi, n_scan=args.scan or 41,
                  **_multibody_floquet_options(args))
    else:
        from comparisons.paper import name_zones

        _exudyn_only(args)
        z = zones(model, args.gamma, lo, hi, n_scan=args.scan or 2001, method=args.method)
        if spec.machine == models.JOINT:  # the paper's numerals, where the case is the paper's
            z.intervals = name_zones(case, z.intervals)
    payload = {**z.to_dict(), "case": case.name, "model": args.model}
    lines = [f"{case.name}, {args.model}, Gamma = {args.gamma:g} ({case.torque(args.gamma):.4g} N m): "
             f"unstable intervals in nu = {lo:g}..{hi:g} (scan step {z.scan_step:.2e})"] + [
        f"  {iv['label']:<28} nu = {iv['nu_lo']:.5f} .. {iv['nu_hi']:.5f}   width {iv['width_rpm']:7.2f} rpm"
        for iv in z.intervals]
    _emit(args, payload, lines)


def cmd_chart(args):
    from ..paths import npz_bytes, write_outputs
    from ..plotting import figure_bytes

    case = _case(args)
    model = _model(args, case, "chart")
    chart = models.spec_of(model).analysis("chart")
    nus, gammas = parse_range(args.nu, "nu"), parse_range(args.gamma, "gamma")
    if np.any(nus <= 0) or np.any(gammas < 0):
        raise InputError("--nu values must be > 0 and --gamma values >= 0")
    from comparisons.paper import name_chart

    from .. import sweep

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


def cmd_campbell(args):
    from ..paths import write_outputs
    from ..plotting import figure_bytes

    case = _case(args)
    model = _model(args, case, "campbell")
    diagram = models.spec_of(model).analysis("campbell")
    nus = parse_range(args.nu, "nu")
    if np.any(nus <= 0):
        raise InputError("--nu values must be > 0")
    gamma = case.gamma_max if args.gamma is None else args.gamma
    from comparisons.paper import name_zone_rows
    from comparisons.points import operating_speeds

    from .. import sweep

    lo, hi = operating_speeds(case)
    with sweep.recorded() as stats:
        res = diagram(model, nus, gamma, box=(lo, hi, case.gamma_max))
    res.zones = name_zone_rows(case, res.zones)
    out = Path(args.out)
    stem = f"campbell_{case.name}_{args.model}"
    import json

    write_outputs(out, {f"{stem}.json": json.dumps(_stamped(args, res).to_dict()),
                        f"{stem}.png": figure_bytes(res.plot(), provenance=_provenance(args))},
                  f"the Campbell diagram of {case.name}, {args.model}")
    payload = {**{k: v for k, v in res.to_dict().items() if k != "fields"},
               "files": [f"{stem}.json", f"{stem}.png"], "sweep": sweep.summarize(stats)}
    lines = [f"wrote {out / stem}.json and .png: {len(nus)} speeds, Gamma = {gamma:g} "
             f"({case.torque(gamma):.4g} N m), lines {'followed' if res.followed else 'NOT followed (finer --nu)'}"]
    lines += [f"  {z['label']:<28} nu = {z['nu_lo']:.5f} .. {z['nu_hi']:.5f}   crossing "
              + ("-" if c is None else f"{c[0]:.5f}") for z, c in zip(res.zones, res.crossings)]
    _emit(args, payload, lines)


def cmd_design(args):
    from comparisons.design_report import run

    case = _case(args)
    name, options = None, {}
    if args.model is not None:
        model = _model(args, case, "chart")
        name = models.spec_of(model).name
        options = model_options(args, models.get(name))
    out = Path(args.out)
    res = run(case, out, name, args.change, progress=_progress_lines(args), options=options)
    payload = {**{k: v for k, v in res.to_dict().items() if k != "fields"},
               "files": ["design.md", "design.json", res.campbell, *res.figures.values()]}
    lines = [f"wrote {out / 'design.md'}: {case.name}, {res.model}, the range is "
             f"{'clear' if res.clear else 'NOT clear'}"]
    lines += [f"  {c['text']:<40} {c['status']:<14} {c['describe']}" for c in res.changes]
    _emit(args, payload, lines)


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

    from ..driveline_case import load_machine

    cases = [load_machine(c) for c in (args.case or ["lab"])]
    plan(cases, args.only)  # unknown names and an empty plan fail before any work
    res = run_suite(cases, Path(args.out), quick=args.quick, only=args.only,
                    thorough=args.thorough,
                    progress=_progress_lines(args))
    failed = [f"{r.name} ({r.case})" for r in res if r.failed]
    ran = [r for r in res if r.status != "not applicable"]
    na = len(res) - len(ran)
    print(f"wrote {Path(args.out) / 'report.md'} and results.json: {len(ran) - len(failed)} of "
          f"{len(ran)} checks passed" + (f" ({na} not applicable)" if na else "")
          + (f"; failed: {', '.join(failed)}" if failed else ""))
    if failed:
        raise SystemExit(1)


def cmd_continue(args):
    """Periodic steady states continued in one parameter (ujoint/steady.py, through the
    model's row: reduced_models/steady.py, multibody/steady.py)."""
    from ..paths import npz_bytes, write_outputs
    from ..plotting import figure_bytes
    from .common import model_options

    case = _case(args)
    model = _model(args, case, "continue")
    spec = models.spec_of(model)
    branch = spec.analysis("continue")
    if args.param in ("nu", "gamma") and getattr(args, args.param) is not None:
        raise InputError(f"--{args.param} is the continued parameter (--from, --to); give the "
                         f"other of --nu and --gamma")
    need = [k for k in ("nu", "gamma") if k != args.param and getattr(args, k) is None]
    if need:
        raise InputError(f"--{need[0]} is required: the value held along the branch")
    if args.doubled is not None and spec.multibody:
        raise InputError(f"--doubled: {spec.name}'s period map is measured from runs and cannot "
                         "be composed with itself (branch switching needs P o P); the reduced "
                         "models switch branches")
    options = model_options(args, spec)
    r = branch(model, args.param, args.param_from, args.param_to, nu=args.nu, gamma=args.gamma,
               factory=lambda c: models.make(spec.name, c, **options), ds=args.ds,
               max_points=args.max_points)
    if args.doubled is not None:
        pds = [i for i, b in enumerate(r.bifurcations) if b["kind"] == "period-doubling"]
        if not pds:
            raise InputError("--doubled: the branch has no period doubling to switch at")
        from reduced_models.steady import doubled_branch

        r = doubled_branch(model, r, pds[0], args.doubled, ds=args.ds, max_points=args.max_points)
    d = r.to_dict()
    payload = {k: v for k, v in d.items() if k != "fields"}
    lines = [f"{case.name}, {args.model}: {len(r.values)} periodic steady states"
             f"{' of period 2' if r.periods == 2 else ''} in {args.param} = "
             f"{payload['range'][0]:.6g}..{payload['range'][1]:.6g} "
             f"({'Gamma' if args.param == 'nu' else 'nu'} = "
             f"{r.gamma if args.param == 'nu' else r.nu:g}); {r.stop}",
             f"  peak: {1e3 * payload['peak']['displacement']:.5g} mm at {args.param} = "
             f"{payload['peak']['param']:.6g} ({'stable' if payload['peak']['stable'] else 'unstable'})"]
    lines += [f"  {b['kind']:<16} at {args.param} = {b['param']:.6g}, displacement "
              f"{1e3 * b['displacement']:.5g} mm" for b in r.bifurcations]
    if args.out:
        stem = f"branch_{case.name}_{args.model}_{args.param}"
        write_outputs(args.out, {f"{stem}.npz": npz_bytes(_stamped(args, r).save),
                                 f"{stem}.png": figure_bytes(r.plot(), provenance=_provenance(args))},
                      f"the branch of {case.name}, {args.model} in {args.param}")
        payload["files"] = [f"{stem}.npz", f"{stem}.png"]
        lines.append(f"  wrote {args.out}/{stem}.npz and .png")
    _emit(args, payload, lines)
