"""Wall seconds per simulated driving revolution of the Exudyn models (run by hand).

Laboratory case, forced-resonance point nu = 0.0605, Gamma = 0.0002, at the step the study
in benchmarks/multibody_steps.py chooses (``default_steps``: 640 per revolution here).

Baseline, measured in the same run: the same model with Exudyn's default solver settings
(dense linear solver, modified Newton with the Jacobian kept across steps, spectral radius
0.9, a solution file every 0.01 s, step halving on failure), except the Newton absolute
tolerance, which must be loosened to 1e-7 for the beam to run at all (docs/multibody.md, "Exudyn facts"). The tuned
settings are ``default_settings``; for the beam: sparse LU, modified Newton with one
Jacobian per step, spectral radius 0.8, no solution file. Also shown: full Newton (the beam
default until the rotation-vector cross was replaced, docs/multibody.md) and the tuned
settings on 2 threads (off by default so that parallel sweeps do not oversubscribe).

This machine's speed drifts by tens of percent from one minute to the next, so the
variants run in interleaved rounds: the table gives each one's fastest round and the
median over rounds of its per-round ratio to the baseline. Accuracy: largest deviation
from a reference at 4x the step with full Newton and rtol 1e-10, for the bearing-end
displacement (over its peak), the driven spin ratio and the driving torque (over its peak).

Usage: ``python benchmarks/bench_multibody.py [--revolutions R] [--rounds N]``.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from multibody import make_model
from multibody.simulate import default_settings, simulate
from ujoint.cases import load_case
from ujoint.models import EXUDYN_BEAM, EXUDYN_RIGID

NU, GAMMA = 0.0605, 0.0002


def deviations(r, ref):
    scale = max(ref.peak("U@1"), ref.peak("V@1"))
    uv = max(np.max(np.abs(r.outputs[k] - ref.outputs[k])) for k in ("U@1", "V@1")) / scale
    spin = np.max(np.abs(r.outputs["spin"] - ref.outputs["spin"]))
    torque = (np.max(np.abs(r.outputs["torque"] - ref.outputs["torque"]))
              / np.max(np.abs(ref.outputs["torque"])))
    return f"{uv:.1e} / {spin:.1e} / {torque:.1e}"


def variants(m, beam):
    tuned = default_settings(m, NU)
    out = {"baseline": default_settings(m, NU, sparse=False, modified_newton=True,
                                        jacobian_every_step=False, spectral_radius=0.9,
                                        solution_file=True, adaptive_step=True,
                                        newton_atol=1e-7 if beam else 1e-10),
           "tuned": tuned}
    if beam:
        out["full Newton"] = default_settings(m, NU, modified_newton=False)
    out["tuned, 2 threads"] = default_settings(m, NU, threads=2)
    return out


def main(argv=None):
    p = argparse.ArgumentParser()
    p.add_argument("--revolutions", type=float, default=5.0)
    p.add_argument("--rounds", type=int, default=5)
    a = p.parse_args(argv)
    case = load_case("lab")
    print("| model | settings | steps/rev | fastest s/rev | speed-up (fastest) |"
          " speed-up (median per round) | deviation displacement / spin / torque |")
    print("|---|---|---|---|---|---|---|")
    for name, el in ((EXUDYN_RIGID, None), (EXUDYN_BEAM, 16), (EXUDYN_BEAM, 32)):
        m = make_model(name, case, elements=el)
        runs = variants(m, el is not None)
        steps = runs["tuned"].steps_per_rev
        ref = simulate(m, NU, GAMMA, a.revolutions,
                       settings=default_settings(m, NU, steps_per_rev=4 * steps,
                                                 modified_newton=False, newton_rtol=1e-10))
        walls = {k: [] for k in runs}
        last = {}
        for _ in range(a.rounds):
            for k, st in runs.items():
                t = time.perf_counter()
                last[k] = simulate(m, NU, GAMMA, a.revolutions, settings=st)
                walls[k].append((time.perf_counter() - t) / a.revolutions)
        base = np.array(walls["baseline"])
        label = name if el is None else f"{name} {el} el"
        for k, w in walls.items():
            w = np.array(w)
            print(f"| {label} | {k} | {runs[k].steps_per_rev} | {w.min():.3f} |"
                  f" {base.min() / w.min():.2f}x | {np.median(base / w):.2f}x |"
                  f" {deviations(last[k], ref)} |", flush=True)


if __name__ == "__main__":
    main()
