"""Seconds per multibody Floquet point against a 40-revolution growth run (run by hand).

Laboratory case, straight joint, Gamma = 0.0008:

* exudyn-rigid at the centre of zone I (nu = 0.066938): :func:`multibody.floquet.period_map`
  (9 runs of 5/8 revolution and the same at 3/4 of the steps for the step error) against
  a 40-revolution growth run from a 1e-5 rad start, the time-response measurement
  validate used alone before (:func:`comparisons.growth.measured_growth`);
* exudyn-beam, 16 elements, the 6 lowest lateral modes, at the torque flutter point
  (nu = 0.3 nu_n1 = 0.02): the period map (25 runs, on the sweep's workers) against a
  40-revolution run at the same step.

The baselines are measured in the same run, on the same settings, with the cache off. The
growth rate each gives is printed beside the reduced model's (the reference of validate),
so the speed is compared at the accuracy each reaches.

Usage: ``python benchmarks/bench_multibody_floquet.py [--beam-revolutions R]``. The beam
baseline runs R revolutions (default 10) from a 1e-10 rad start and its time is scaled to
40: at this point the bending pairs flutter at 1.34 /s, so a 40-revolution run (44 s)
leaves every sanity bound whatever it starts from.
"""

from __future__ import annotations

import argparse
import time

from comparisons.growth import measured_growth
from comparisons.points import growth_gamma, rest_frequencies, straight, zone
from multibody import make_model
from multibody.floquet import floquet_settings, lateral_basis, period_map
from multibody.simulate import simulate
from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.multipliers import multipliers
from ujoint import config
from ujoint.cases import load_case
from ujoint.models import EXUDYN_BEAM, EXUDYN_RIGID


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--beam-revolutions", type=float, default=10.0)
    args = ap.parse_args(argv)
    lab = load_case("lab")
    sc, g = straight(lab), growth_gamma(lab)
    z = zone(lab, g)
    nu1 = 0.5 * (z["nu_lo"] + z["nu_hi"])
    rows = []
    with config.settings(cache=False):
        rigid = make_model(EXUDYN_RIGID, sc)
        ref = multipliers(RigidLinear(sc), nu1, g).growth_per_revolution[0]
        fl, t_fl = timed(lambda: period_map(rigid, nu1, g))
        run, t_run = timed(lambda: simulate(rigid, nu1, g, 40, initial=(1e-5, 1e-5)))
        fit = measured_growth(run)
        rows.append((f"{EXUDYN_RIGID}, zone I", "per rev", ref,
                     fl.growth_per_revolution[0], t_fl, fit.growth_per_revolution, t_run))

        beam = make_model(EXUDYN_BEAM, sc, elements=16)
        nu_f = 0.3 * rest_frequencies(sc)[0]
        ref_b = multipliers(FlexibleLinear(sc, 3), nu_f, g).of_pair(1)
        fb, t_fb = timed(lambda: period_map(beam, nu_f, g, n_modes=6))
        st = floquet_settings(beam, nu_f, lateral_basis(beam, 6))
        _, t_rb = timed(lambda: simulate(beam, nu_f, g, args.beam_revolutions,
                                         initial=(1e-10, 1e-10), settings=st))
        t_rb *= 40.0 / args.beam_revolutions
        rows.append((f"{EXUDYN_BEAM} 16 el, m = 6, torque flutter, bending pair 1", "per s",
                     ref_b, fb.of_pair(1), t_fb, float("nan"), t_rb))
    print(f"{'point':<58} {'reference':>10} {'Floquet':>10} {'s':>7} {'40-rev fit':>10} "
          f"{'s':>7} {'ratio':>6}")
    for name, unit, r, f, tf, m, tr in rows:
        print(f"{name:<58} {r:10.5f} {f:10.5f} {tf:7.1f} {m:10.5f} {tr:7.1f} {tr / tf:6.2f}"
              f"  ({unit})")
    print("ratio: seconds of the 40-revolution run over seconds of the Floquet point; the "
          "beam's 40-revolution time is scaled from --beam-revolutions; it is not fitted "
          "here (validate fits the beam per pair over a window of seconds, comparisons/"
          "pair_runs.py)")


if __name__ == "__main__":
    main()
