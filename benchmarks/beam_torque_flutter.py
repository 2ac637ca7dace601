"""Torque flutter of the Exudyn beam, growth per mode pair (run by hand; ~10 minutes).

Laboratory case, straight joint (alpha0 = delta0 = 0), ``exudyn-beam``, bearing dampers
as in the case, power-consistent load law. Each run records every beam node
(``simulate(..., record_nodes=True)``), projects the lateral displacements and velocities
on the at-rest lateral modes (:mod:`multibody.modal`) and fits, per pair (bearing pair,
first and second bending pairs), the growth of the pair's modal energy over the window
from 0.5 s after the torque ramp to the end of the run.

Start: a rigid tilt of 1e-6 rad in both planes (the bearing pair, ~5e-7 m) and an
initial-velocity kick of the at-rest shapes of the first and second bending pairs, 1e-8 m
each (:meth:`multibody.modal.LateralModes.kick`), so that every pair is excited by its own
start rather than through the torque ramp. The torque ramp lasts 2.2 s at both speeds
(``ramp_revolutions`` set per nu: two revolutions at nu = 0.02, 0.3 at nu = 0.003, where
the default two revolutions would take 15 s), then 5.8 s at full torque.

Sections printed:

1. Numerical damping: Gamma = 0, nu = 0.02, at the default step and at 4x, against the
   physical decay ``zeta omega`` of the at-rest damped modes (bearing dampers only).
2. The table: follower and axial load torque, Gamma = 0.0002, 0.0004, 0.0008 at
   nu = 0.003 and Gamma = 0.0008 at nu = 0.02, at 4x the default step (the default step,
   320 per period of the bearing mode, gives the second bending pair omega h ~ 0.8, where
   generalized-alpha with spectral radius 0.8 damps it by ~0.45 /s; section 1).
3. Step convergence, nu = 0.02, Gamma = 0.0008, follower: 1x, 2x, 4x, 8x the default steps
   per revolution of :func:`multibody.simulate.default_settings`.
4. Mesh: 16 against 32 elements at 4x, same point.

The corrected reduced model's rates (quoted in the task that asked for this benchmark,
not computed here): first pair 1.19 /s, second 1.31 /s at nu = 0.003; 1.32 and 1.44 /s at
nu = 0.02 (follower, Gamma = 0.0008). Usage: ``python benchmarks/beam_torque_flutter.py``.
"""

from __future__ import annotations

import math
import time

from multibody import make_model
from multibody.frequencies import natural_frequencies
from multibody.modal import lateral_modes, run_growth
from multibody.simulate import default_settings, simulate
from ujoint.cases import load_case
from ujoint.models import EXUDYN_BEAM

ELEMENTS = 16
RAMP_SECONDS, SECONDS = 2.2, 8.0
TILT = (1e-6, 1e-6)
KICK = 1e-8  # m, first and second bending pairs
PAIRS = (0, 1, 2)
TABLE_FACTOR = 4
POINTS = [(0.003, 0.0002), (0.003, 0.0004), (0.003, 0.0008), (0.02, 0.0008)]
REDUCED = {(0.003, 1): 1.19, (0.003, 2): 1.31, (0.02, 1): 1.32, (0.02, 2): 1.44}

_modes = {}


def modes_of(model):
    key = (model.elements, model.load_type)
    if key not in _modes:
        _modes[key] = lateral_modes(model)
    return _modes[key]


def run(case, nu, gamma, load_type="follower", elements=ELEMENTS, factor=TABLE_FACTOR):
    """Growth per pair ({order: PairGrowth}), the steps per revolution and the wall time."""
    t_rev = 2.0 * math.pi / (nu * case.omega0)
    m = make_model(EXUDYN_BEAM, case, elements=elements, load_type=load_type,
                   ramp_revolutions=RAMP_SECONDS / t_rev)
    modes = modes_of(m)
    n0 = default_settings(m, nu).steps_per_rev
    steps = factor * n0
    # every step sampled: at one sample per default step the lateral modes above the basis
    # that a finer step leaves alive (and which flutter too) alias into the bearing band
    # (measured: bearing pair +0.32 /s, R2 0.55, against -0.0001 /s sampled every step)
    st = default_settings(m, nu, steps_per_rev=steps, samples_per_rev=steps)
    kick = modes.kick({("pair", 1): KICK, ("pair", 2): KICK})
    wall = time.perf_counter()
    r = simulate(m, nu, gamma, SECONDS / t_rev, initial=TILT, settings=st, record_nodes=True,
                 initial_velocity=kick)
    wall = time.perf_counter() - wall
    return run_growth(modes, r, m, orders=PAIRS), steps, wall


def cell(p):
    flag = " (round-off)" if p.roundoff else ""
    return f"{p.rate_per_s:+.4f} (R2 {p.r2:.4f}){flag}"


def main():
    lab = load_case("lab").replace(alpha0=0.0, delta0=0.0)
    start = time.perf_counter()

    print("## 1. Numerical damping: Gamma = 0, nu = 0.02, follower, 16 elements\n")
    fr = natural_frequencies(make_model(EXUDYN_BEAM, lab, elements=ELEMENTS), n_modes=6)
    decay = -fr.damping_ratio * fr.nu_n * lab.omega0
    print("physical decay -zeta omega (1/s) of the at-rest damped modes, x/y: "
          + ", ".join(f"{d:+.4f}" for d in decay) + "\n")
    print("| steps/rev | bearing pair | bending 1 | bending 2 | wall s |")
    print("|---|---|---|---|---|")
    for factor in (1, TABLE_FACTOR):
        g, steps, wall = run(lab, 0.02, 0.0, factor=factor)
        print(f"| {steps} | " + " | ".join(cell(g[k]) for k in PAIRS) + f" | {wall:.0f} |",
              flush=True)

    print(f"\n## 2. Growth per second by pair ({ELEMENTS} elements, {TABLE_FACTOR}x the default"
          f" step; window from {RAMP_SECONDS + 0.5:g} s to the end, {SECONDS:g} s)\n")
    print("| load | nu | Gamma | steps/rev | bearing pair | bending 1 | bending 2 |"
          " bending 1 per rev | bending 2 per rev | reduced 1 / 2 (quoted) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    table = {}
    for load_type in ("follower", "axial"):
        for nu, gamma in POINTS:
            g, steps, wall = run(lab, nu, gamma, load_type)
            table[load_type, nu, gamma] = g
            red = (f"{REDUCED[nu, 1]} / {REDUCED[nu, 2]}" if load_type == "follower"
                   and gamma == 0.0008 else "")
            print(f"| {load_type} | {nu} | {gamma} | {steps} | "
                  + " | ".join(cell(g[k]) for k in PAIRS)
                  + f" | {g[1].rate_per_rev:+.4f} | {g[2].rate_per_rev:+.4f} | {red} |", flush=True)

    print("\n## 3. Step convergence: nu = 0.02, Gamma = 0.0008, follower, 16 elements\n")
    print("| steps/rev | omega h, pair 2 | bending 1 | bending 2 | bearing pair | wall s |")
    print("|---|---|---|---|---|---|")
    for factor in (1, 2, TABLE_FACTOR, 8):
        if factor == TABLE_FACTOR:
            g, steps, wall = table["follower", 0.02, 0.0008], None, float("nan")
            steps = TABLE_FACTOR * default_settings(
                make_model(EXUDYN_BEAM, lab, elements=ELEMENTS), 0.02).steps_per_rev
        else:
            g, steps, wall = run(lab, 0.02, 0.0008, factor=factor)
        wh = max(g[2].nu_n) * lab.omega0 * 2.0 * math.pi / (0.02 * lab.omega0 * steps)
        print(f"| {steps} | {wh:.3f} | {cell(g[1])} | {cell(g[2])} | {cell(g[0])} |"
              f" {wall:.0f} |", flush=True)

    print(f"\n## 4. Mesh: nu = 0.02, Gamma = 0.0008, follower, {TABLE_FACTOR}x the default step\n")
    print("| elements | nu_n pair 1 | bending 1 | nu_n pair 2 | bending 2 | wall s |")
    print("|---|---|---|---|---|---|")
    for n in (ELEMENTS, 32):
        if n == ELEMENTS:
            g, wall = table["follower", 0.02, 0.0008], float("nan")
        else:
            g, _, wall = run(lab, 0.02, 0.0008, elements=n)
        print(f"| {n} | {g[1].nu_n[0]:.5f} / {g[1].nu_n[1]:.5f} | {cell(g[1])} | "
              f"{g[2].nu_n[0]:.5f} / {g[2].nu_n[1]:.5f} | {cell(g[2])} | {wall:.0f} |", flush=True)
    print(f"\ntotal wall time {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
