"""Mesh study of the beam model: bending frequencies at rest for 8-64 elements (by hand).

For each case and beam theory, the first bending pair nu_n3, nu_n4 (x and y planes) against
the exact pinned-spring Euler-Bernoulli roots of eq 34 and against the reduced flexible
model (N = 6, both rotary forms). Straight joint for the Euler-Bernoulli comparison (eq 34
has no joint), the case's joint otherwise. Usage: ``python benchmarks/multibody_mesh.py``.
"""

from __future__ import annotations

import numpy as np

from multibody import make_model
from multibody.frequencies import natural_frequencies
from reduced_models import FlexibleLinear
from reduced_models.frequencies import natural_frequencies as reduced_frequencies
from reduced_models.galerkin import spring_roots
from ujoint.cases import load_case
from ujoint.models import EXUDYN_BEAM


def bending(case, theory, n, cross_inertia=None):
    r = natural_frequencies(make_model(EXUDYN_BEAM, case, elements=n, beam_theory=theory,
                                       cross_inertia=cross_inertia), n_modes=4)
    kinds = r.extras["kind"][2:]
    return {k: f for k, f in zip(kinds, r.nu_n[2:])}


def main():
    for name in ("lab", "automotive"):
        case = load_case(name)
        eb = {"x-plane": spring_roots(case.kx_beam, 2)[1] ** 2 / np.pi**2,
              "y-plane": spring_roots(case.ky_beam, 2)[1] ** 2 / np.pi**2}
        red = {rot: reduced_frequencies(FlexibleLinear(case, terms=6, rotary=rot)).nu_n[2:4]
               for rot in ("paper", "consistent")}
        print(f"\n### {case.name}\n")
        print(f"eq 34 (Euler-Bernoulli, exact): x {eb['x-plane']:.5f}, y {eb['y-plane']:.5f}; "
              f"reduced N = 6, paper rotary form: {red['paper'][0]:.5f} / {red['paper'][1]:.5f};"
              f" consistent form: {red['consistent'][0]:.5f} / {red['consistent'][1]:.5f}\n")
        print("| elements | EB x (err) | EB y (err) | Rayleigh x / y | Timoshenko x / y |")
        print("|---|---|---|---|---|")
        straight = case.replace(alpha0=0.0, delta0=0.0)
        for n in (8, 16, 32, 64):
            e = bending(straight, "euler-bernoulli", n, cross_inertia=1e-6 * case.Jz)
            ry = bending(case, "rayleigh", n)
            ti = bending(case, "timoshenko", n)
            cells = [f"{e[k]:.5f} ({100 * (e[k] / eb[k] - 1):+.3f} %)" for k in ("x-plane", "y-plane")]
            print(f"| {n} | {cells[0]} | {cells[1]} | {ry['x-plane']:.5f} / {ry['y-plane']:.5f} |"
                  f" {ti['x-plane']:.5f} / {ti['y-plane']:.5f} |", flush=True)


if __name__ == "__main__":
    main()
