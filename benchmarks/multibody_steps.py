"""Time-step and Newton-tolerance study of the Exudyn models (run by hand; a few minutes).

Reference responses (laboratory case, fixed bearing, power load law):

* rigid: nu = 0.0605, Gamma = 0.0002 (the forced resonance at nu_n2 / 2), 20 revolutions;
* beam: the same point, and nu = 0.78, Gamma = 0.0002 (the forced resonance of the first
  bending mode, nu_n3 / 2), 20 revolutions.

For each steps-per-revolution value the script prints the largest deviation of the
bearing-end displacement U(1), V(1) from the finest run (relative to the finest run's peak)
and the wall time. Usage: ``python benchmarks/multibody_steps.py [--quick]``.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from comparisons.runs import Failed, Run, simulate_all
from multibody import make_model
from multibody.simulate import default_settings, default_steps
from ujoint.cases import load_case
from ujoint.models import EXUDYN_BEAM, EXUDYN_RIGID


def study(model, nu, gamma, revolutions, steps, **changes):
    """Runs at every step count through the sweep interface (parallel, cached); the wall
    time of each is measured inside its worker (one run per core, so comparable)."""
    done = simulate_all([Run(model, nu, gamma, revolutions,
                             settings=default_settings(model, steps_per_rev=n, **changes),
                             allow_failure=True) for n in steps], label=f"steps {model.name}")
    ref = done[-1]
    scale = max(ref.peak("U@1"), ref.peak("V@1"))
    rows = []
    for n, r in zip(steps, done):
        if isinstance(r, Failed):
            rows.append((n, float("nan"), float("nan")))
            continue
        err = max(np.max(np.abs(r.outputs[k] - ref.outputs[k])) for k in ("U@1", "V@1")) / scale
        rows.append((n, err, r.settings["wall_seconds"]))
    return rows, scale


def main(argv=None):
    p = argparse.ArgumentParser()
    p.add_argument("--quick", action="store_true")
    a = p.parse_args(argv)
    case = load_case("lab")
    steps = [128, 256, 512, 1024] if a.quick else [128, 256, 512, 1024, 2048, 4096]
    plan = [(EXUDYN_RIGID, None, 0.04), (EXUDYN_RIGID, None, 0.0605),
            (EXUDYN_BEAM, 16, 0.0605), (EXUDYN_BEAM, 32, 0.0605),
            (EXUDYN_BEAM, 16, 0.78), (EXUDYN_BEAM, 32, 0.78)]
    print("| model | elements | nu | steps/rev (default) | max dev of U(1), V(1) / peak | wall s |")
    print("|---|---|---|---|---|---|")
    for name, el, nu in plan:
        model = make_model(name, case, elements=el)
        rows, scale = study(model, nu, 0.0002, 20, steps)
        default = default_steps(model, nu)
        for n, err, wall in rows[:-1]:
            tag = f"{n} (default {default})" if n == rows[0][0] else f"{n}"
            shown = "Newton failed" if err != err else f"{err:.2e}"
            print(f"| {name} | {el or '-'} | {nu} | {tag} | {shown} | {wall:.2f} |")
        print(f"| {name} | {el or '-'} | {nu} | {rows[-1][0]} | reference (peak {1e3 * scale:.3f} mm)"
              f" | {rows[-1][2]:.2f} |")
        sys.stdout.flush()
    # Newton absolute tolerance of the beam (residuals in N; EA ~ 3.7e6 N)
    model = make_model(EXUDYN_BEAM, case, elements=16)
    print("\n| beam newton_atol | max dev / peak vs 3e-8 | wall s |\n|---|---|---|")
    atols = (1e-5, 1e-6, 1e-7, 3e-8)
    *runs, ref = simulate_all([Run(model, 0.0605, 0.0002, 20, settings=default_settings(
        model, 0.0605, newton_atol=a)) for a in atols], label="newton_atol")
    scale = max(ref.peak("U@1"), ref.peak("V@1"))
    for atol, r in zip(atols, runs):
        err = max(np.max(np.abs(r.outputs[k] - ref.outputs[k])) for k in ("U@1", "V@1")) / scale
        print(f"| {atol:g} | {err:.2e} | {r.settings['wall_seconds']:.2f} |")


if __name__ == "__main__":
    main()
