"""The argument parser of every command."""

from __future__ import annotations

from .. import models
from ..cases import (
    BEARING_LAWS,
    DRIVERS,
    LOAD_LAWS,
    LOAD_TYPES,
    TORQUE_FORMS,
    TORSIONS,
)
from .args import (
    CHECK_NAMES,
    METHODS,
    _address,
    _elements,
    _integer,
    _modes,
    _non_negative,
    _pair,
    _Parser,
    _positive,
    _scan,
    _segments,
    _steps,
    _terms,
    _workers,
)
from .commands import (
    cmd_campbell,
    cmd_cases,
    cmd_chart,
    cmd_continue,
    cmd_design,
    cmd_floquet,
    cmd_flutter,
    cmd_frequencies,
    cmd_kinematics,
    cmd_reproduce,
    cmd_simulate,
    cmd_validate,
    cmd_zones,
)
from .common import declares

# the design variables of ``ujoint design`` (comparisons.design.CHANGES, spelled there)
DESIGN_CHANGES = ("bearing-damping", "cx", "cy", "material-damping", "bearing-stiffness",
                  "joint-angle")


# ---------------------------------------------------------------------------------------
def build_parser():
    p = _Parser(prog="ujoint", description="Stability of a shaft driven through a universal joint.")
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)

    def takes(choices, flag):
        return any(declares(s, flag) for s in map(models.get, choices))

    def common(sp, analysis=None, default_model=None):
        # the models of the command's analysis, from the registry (aliases too)
        model_choices = models.names(analysis, aliases=True, machine=None) if analysis else None
        sp.add_argument("--case", default="lab", help="built-in name (lab, automotive) or TOML path")
        sp.add_argument("--json", action="store_true", help="print one JSON document")
        if model_choices:
            sp.add_argument("--model", default=default_model, help=" | ".join(model_choices))
            sp.add_argument("--terms", type=_terms, default=None,
                            help="flexible: Galerkin terms per plane (default 3)")
            if takes(model_choices, "modes"):
                sp.add_argument("--modes", type=_modes, default=None,
                                help="fe: keep the m lowest at-rest modes, 'converged' (the "
                                     "default: those that move by under 0.1 %% when the mesh is "
                                     "doubled) or 'all' (every nodal dof);"
                                     " exudyn-beam (floquet, zones): lateral modes of the "
                                     "period map (default 6)")
            if takes(model_choices, "segments"):
                sp.add_argument("--segments", type=_segments, default=None,
                                help="driveline models: elements per shaft (default 1)")
            if takes(model_choices, "elements"):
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

    sp = sub.add_parser("cases", help="list the built-in cases and drivelines")
    sp.add_argument("--json", action="store_true")
    sp.set_defaults(func=cmd_cases)

    sp = sub.add_parser("kinematics", help="exact speed of every shaft of a driveline (or of "
                        "a case's one joint), its residual fluctuation and equivalent angle")
    sp.add_argument("--case", default="propshaft-z", help="built-in driveline or case name, "
                    "or a TOML path (a driveline file or a case file)")
    sp.add_argument("--json", action="store_true", help="print one JSON document")
    sp.add_argument("--out", help="folder for kinematics_NAME.json and .png")
    sp.set_defaults(func=cmd_kinematics)

    sp = sub.add_parser("frequencies", help="natural frequencies at Gamma = 0")
    common(sp, "frequencies", models.RIGID_ALIAS)
    sp.add_argument("--nu", type=_non_negative("nu"), default=0.0)
    sp.set_defaults(func=cmd_frequencies)

    sp = sub.add_parser("flutter", help="flutter boundary Gamma_f(nu), eqs 35-37")
    common(sp, "flutter", models.RIGID_ALIAS)
    sp.add_argument("--nu", metavar="A:B:N")
    sp.add_argument("--gamma-max", type=_positive("gamma-max"), default=1.0)
    sp.add_argument("--out", help="directory for flutter.npz and flutter.png")
    sweep_flags(sp)
    sp.set_defaults(func=cmd_flutter)

    sp = sub.add_parser("simulate", help="direct integration (free and forced response)")
    common(sp, "simulate", models.RIGID_LINEAR)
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
    common(sp, "floquet", models.FLEXIBLE)
    sp.add_argument("--nu", type=_positive("nu"), required=True)
    sp.add_argument("--gamma", type=_non_negative("gamma"), required=True)
    method_flag(sp, ("monodromy", "hill"), "monodromy matrix (the fixed-step reference "
                    "engine: eigenvectors name the modes) or Hill's method (exponents only); "
                    "the Exudyn models: perturbed runs of one period (multibody/floquet.py)")
    step_flags(sp)
    sweep_flags(sp)
    sp.set_defaults(func=cmd_floquet)

    sp = sub.add_parser("zones", help="unstable intervals in nu at one Gamma (monodromy)")
    common(sp, "zones", models.RIGID_ALIAS)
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
    common(sp, "chart", models.RIGID_ALIAS)
    sp.add_argument("--nu", metavar="A:B:N", required=True)
    sp.add_argument("--gamma", metavar="A:B:N", required=True)
    sp.add_argument("--out", required=True)
    method_flag(sp)
    sweep_flags(sp)
    sp.set_defaults(func=cmd_chart)

    sp = sub.add_parser("campbell", help="Campbell diagram: at-speed frequencies tracked by "
                        "mode shape, the 1x/2x/4x lines, the Floquet zones as tongues")
    common(sp, "campbell", models.RIGID_ALIAS)
    sp.add_argument("--nu", metavar="A:B:N", required=True)
    sp.add_argument("--gamma", type=_non_negative("gamma"), help="the torque of the frequencies "
                    "and zones (default: the case's gamma_max)")
    sp.add_argument("--out", required=True)
    sweep_flags(sp)
    sp.set_defaults(func=cmd_campbell)

    sp = sub.add_parser("design", help="design answers: margins to every zone, the least "
                        "change that clears the operating range, rules of thumb (design.md)")
    common(sp, "chart")
    sp.add_argument("--change", action="append", metavar="NAME", choices=DESIGN_CHANGES,
                    help="only this change (repeatable): " + ", ".join(DESIGN_CHANGES))
    sp.add_argument("--out", required=True)
    sp.add_argument("--quiet", action="store_true", help="no progress lines or bars")
    sweep_flags(sp)
    sp.set_defaults(func=cmd_design)

    sp = sub.add_parser("continue", help="periodic steady states continued in nu, Gamma or a "
                        "joint angle (pseudo-arclength; folds, period doublings, "
                        "Neimark-Sacker points)")
    common(sp, "continue", models.RIGID_NONLINEAR)
    sp.add_argument("--param", choices=("nu", "gamma", "alpha0", "delta0"), default="nu",
                    help="the continued parameter (joint angles in degrees)")
    sp.add_argument("--from", dest="param_from", type=float, required=True, help="its first value")
    sp.add_argument("--to", dest="param_to", type=float, required=True, help="its last value")
    sp.add_argument("--nu", type=_positive("nu"), help="the speed ratio held (--param gamma or "
                    "a joint angle)")
    sp.add_argument("--gamma", type=_non_negative("gamma"), help="the torque held (--param nu "
                    "or a joint angle)")
    sp.add_argument("--ds", type=_positive("ds"), default=0.02,
                    help="first arclength step (scaled: 1 = 1 deg of state, or a fifth of the "
                         "range in nu, the range's largest value otherwise)")
    sp.add_argument("--max-points", type=_integer("max-points", 2, 100_000), default=400,
                    help="at most this many points on the branch (default 400)")
    sp.add_argument("--doubled", type=float, metavar="END",
                    help="switch at the first period doubling to the period-2 branch, "
                         "continued to END")
    sp.add_argument("--out", help="directory for the branch (.npz) and its figure")
    sweep_flags(sp)
    sp.set_defaults(func=cmd_continue)

    sp = sub.add_parser("reproduce", help="reduced-model reproduction of the paper, with report")
    sp.add_argument("--case", default="lab")
    sp.add_argument("--out", required=True)
    sp.add_argument("--revolutions", type=_positive("revolutions"), default=1500)
    sp.add_argument("--quiet", action="store_true", help="no progress lines or bars")
    sweep_flags(sp)
    sp.set_defaults(func=cmd_reproduce, joint_deg=None, damping_ratio=None)

    sp = sub.add_parser("validate", help="cross-validation suite: reduced models against Exudyn")
    sp.add_argument("--case", action="append", help="built-in case or driveline, or a TOML path "
                    "(repeatable; default lab); a driveline runs the driveline-* checks")
    sp.add_argument("--only", action="append", metavar="NAME", help="run only this check "
                    f"(repeatable): {', '.join(CHECK_NAMES)} (nonlinear also as fig15)")
    sp.add_argument("--quick", action="store_true", help="CI-sized subset (under 5 minutes)")
    sp.add_argument("--thorough", action="store_true", help="also the time responses' "
                       "second opinions (fitted growth, bisected zone edges, the beam's "
                       "bending resonance in time)")
    sp.add_argument("--out", required=True)
    sp.add_argument("--quiet", action="store_true", help="no progress lines or bars")
    sweep_flags(sp)
    sp.set_defaults(func=cmd_validate, joint_deg=None, damping_ratio=None)
    return p
