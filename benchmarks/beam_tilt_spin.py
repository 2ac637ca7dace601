"""The tilt-spin coupling of the angled joint: the Exudyn beam against the reduced models
(run by hand; about 8 minutes on 2 cores at 32 elements).

Laboratory case at its 10/10 deg joint, nu = 0.08, Gamma = 3e-5, under a load law the beam
implements (nominal-power: T0 / p2 of the undeflected joint, a prescribed load torque),
fixed-axes bearing, elastic torsion. The beam's own multipliers (perturbed runs about its
steady motion, ten lateral modes: the bearing pair and four bending pairs), with the
integrator's spectral radius chosen by ``multibody.integrator.bounded`` (its damping below
5 % of every basis mode's physical damping; reported). Beside them the FE shaft (16
elements, 12 modes) and the Galerkin model (N = 5) with the tilt-spin coupling of
reduced_models/root_spin.py, and the same reduced models under the paper's law (the load
absorbs the spin: no coupling) and with a straight joint.

tests/test_tilt_spin.py quotes the beam's pair near nu_n = 18.4 from this script (32
elements: -0.00420 and -0.01296 per revolution). Usage:
``python benchmarks/beam_tilt_spin.py [elements]``.
"""

from __future__ import annotations

import sys
import time

import numpy as np

from multibody import make_model
from multibody.floquet import period_map
from reduced_models import FlexibleLinear
from reduced_models.fe import FiniteElementShaft
from reduced_models.multipliers import multipliers
from ujoint.cases import load_case
from ujoint.models import EXUDYN_BEAM, FE, FLEXIBLE

NU, GAMMA = 0.08, 3e-5


def pairs(r, nu_n):
    """Growth per revolution of the two halves of the pairs near the at-rest frequencies."""
    out = []
    for f in nu_n:
        sel = np.abs(np.asarray(r.mode_nu_n) - f) < 0.05 * f
        g = np.unique(np.round(np.asarray(r.growth_per_revolution)[sel], 6))[::-1]
        out.append(g[:2])
    return out


def main():
    elements = int(sys.argv[1]) if len(sys.argv) > 1 else 32
    case = load_case("lab").with_idealization(load_law="nominal-power", bearing="fixed-axes",
                                              torsion="elastic")
    t = time.perf_counter()
    beam = period_map(make_model(EXUDYN_BEAM, case, elements=elements), NU, GAMMA, n_modes=10)
    wall = time.perf_counter() - t
    nu_beam = sorted(set(np.round(beam.mode_nu_n, 4)))[::2]
    print(f"## exudyn-beam, {elements} elements ({wall:.0f} s): integrator "
          f"rho_inf {beam.settings['integrator']['rho_inf']}, {beam.settings['steps_per_rev']}"
          f" steps/rev, largest numerical / physical decay "
          f"{beam.settings['integrator']['largest_share']:.2g}\n")
    rows = {EXUDYN_BEAM: pairs(beam, nu_beam)}
    for name, model in ((f"{FE} 16 el / 12 modes", lambda c: FiniteElementShaft(c, elements=16,
                                                                              modes=12)),
                        (f"{FLEXIBLE} N = 5", lambda c: FlexibleLinear(c, 5))):
        for tag, c in (("", case),
                       (", paper's law", case.with_idealization(load_law="driving-torque")),
                       (", straight joint", case.replace(alpha0=0.0, delta0=0.0))):
            r = multipliers(model(c), NU, GAMMA)
            nu_red = [f for f in sorted(set(np.round(r.mode_nu_n, 4)))[::2]][:len(nu_beam)]
            rows[name + tag] = pairs(r, nu_red)
    print("| model | " + " | ".join(f"pair {k}" for k in range(len(nu_beam))) + " |")
    print("|---|" + "---|" * len(nu_beam))
    for name, ps in rows.items():
        print(f"| {name} | " + " | ".join(", ".join(f"{x:+.5f}" for x in p) for p in ps) + " |")


if __name__ == "__main__":
    main()
