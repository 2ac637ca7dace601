"""A 200 x 200 stability chart of a two-joint driveline's torsion against the single-joint
flexible chart of the same size, measured in one run (run by hand; ~1 minute).

Both charts go through the one engine (reduced_models.stability.chart, the default method,
this machine's workers, no cache) on the same number of points: the built-in
``propshaft-z`` with ``driveline-torsion`` (4 elements a shaft: 9 coordinates) around its
second mode's principal zone, and the laboratory's ``flexible`` model (3 terms a plane, its
tilt-spin torsion added: the model the paper's charts use) over nu 0.02..0.3. Prints each
wall time and the ratio (the issue's bound: at most 3).

Usage: ``python benchmarks/bench_driveline_chart.py [--size N]``.
"""

import argparse
import time

import numpy as np

from reduced_models import FlexibleLinear
from reduced_models.stability import chart
from reduced_models.torsion import TorsionLinear
from ujoint import config
from ujoint.cases import load_case
from ujoint.driveline_case import load_driveline


def timed(model, nus, gammas):
    with config.settings(cache=False):
        t = time.perf_counter()
        ch = chart(model, nus, gammas)
        return time.perf_counter() - t, float(np.mean(ch.unstable))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--size", type=int, default=200)
    n = ap.parse_args().size
    d = load_driveline("propshaft-z")
    tors = TorsionLinear(d, segments=4)
    lab = load_case("lab")
    flex = FlexibleLinear(lab, 3)
    t_flex, f_flex = timed(flex, np.linspace(0.02, 0.3, n), np.linspace(0.0, lab.gamma_max, n))
    t_tors, f_tors = timed(tors, np.linspace(1.9, 2.05, n), np.linspace(0.0, 2 * d.gamma_max, n))
    print(f"flexible (lab, {flex.n_dof} dofs):         {t_flex:7.2f} s, unstable {f_flex:.3f}")
    print(f"driveline-torsion (propshaft-z, {tors.n_dof} dofs): {t_tors:7.2f} s, "
          f"unstable {f_tors:.3f}")
    print(f"ratio driveline / single joint: {t_tors / t_flex:.2f} (bound 3)")


if __name__ == "__main__":
    main()
