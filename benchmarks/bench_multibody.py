"""Wall seconds per simulated driving revolution of the Exudyn models (run by hand).

Laboratory case, forced-resonance point nu = 0.0605, Gamma = 0.0002, at the step the study
in benchmarks/multibody_steps.py chooses (``default_steps``: 640 per revolution here).

Baseline, measured in the same run: the same model with Exudyn's default solver settings
(dense linear solver, modified Newton with the Jacobian kept across steps, spectral radius
0.9, a solution file every 0.01 s, step halving on failure), except the Newton absolute
tolerance, which must be loosened to 1e-7 for the beam to run at all (notes.md). Both runs
are checked against a reference at 4x the step for equal accuracy. The tuned settings are
``default_settings``: sparse solver, modified Newton with one Jacobian per step, spectral
radius 0.8, no solution file; also shown with 2 threads (``threads=2``; off by default so
that parallel sweeps do not oversubscribe the cores).

Usage: ``python benchmarks/bench_multibody.py [--revolutions R]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from multibody import make_model
from multibody.simulate import default_settings, simulate
from ujoint.cases import load_case

NU, GAMMA = 0.0605, 0.0002


def timed(model, revolutions, settings):
    t = time.perf_counter()
    r = simulate(model, NU, GAMMA, revolutions, settings=settings)
    return r, (time.perf_counter() - t) / revolutions


def deviation(r, ref):
    scale = max(ref.peak("U@1"), ref.peak("V@1"))
    return max(np.max(np.abs(r.outputs[k] - ref.outputs[k])) for k in ("U@1", "V@1")) / scale


def main(argv=None):
    p = argparse.ArgumentParser()
    p.add_argument("--revolutions", type=float, default=5.0)
    a = p.parse_args(argv)
    case = load_case("lab")
    print("| model | steps/rev | tuned s/rev | tuned, 2 threads | baseline s/rev | speed-up |"
          " speed-up, 2 threads | dev tuned | dev 2 threads | dev baseline |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, el in (("exudyn-rigid", None), ("exudyn-beam", 16), ("exudyn-beam", 32)):
        m = make_model(name, case, elements=el)
        tuned = default_settings(m, NU)
        base = default_settings(m, NU, sparse=False, modified_newton=True,
                                jacobian_every_step=False, spectral_radius=0.9,
                                solution_file=True, adaptive_step=True,
                                newton_atol=1e-7 if el else 1e-10)
        threaded = default_settings(m, NU, threads=2)
        ref = simulate(m, NU, GAMMA, a.revolutions,
                       settings=default_settings(m, NU, steps_per_rev=4 * tuned.steps_per_rev))
        rt, st = timed(m, a.revolutions, tuned)
        rb, sb = timed(m, a.revolutions, base)
        r2, s2 = timed(m, a.revolutions, threaded)
        label = name if el is None else f"{name} {el} el"
        print(f"| {label} | {tuned.steps_per_rev} | {st:.3f} | {s2:.3f} | {sb:.3f} |"
              f" {sb / st:.2f}x | {sb / s2:.2f}x | {deviation(rt, ref):.1e} |"
              f" {deviation(r2, ref):.1e} | {deviation(rb, ref):.1e} |", flush=True)


if __name__ == "__main__":
    main()
