"""Bending-pair flutter of the Exudyn beam against the consistent finite-element shaft, for
each load type the beam can realize (run by hand; ~10-15 minutes).

"The bending-pair flutter appears and disappears in the beam where the consistent reduced
model says it does." Laboratory case, straight joint (alpha0 = delta0 = 0), nu = 0.02,
Gamma = 0.0008 and 0.0002, ``exudyn-beam`` with 16 elements at 4x the default step
(:func:`multibody.simulate.default_settings`; the default step gives the second bending pair
omega h ~ 0.8, where generalized-alpha damps it, see benchmarks/beam_torque_flutter.py),
every step sampled (aliasing, :mod:`multibody.modal`), growth per mode pair from the
projection on the at-rest modes (:func:`multibody.modal.run_growth`).

Variants (the beam's bearing end and load; the reduced model from
:meth:`multibody.model.ExudynModel.reduced_equivalent`):

* (a) ``bearing="pinned"`` + follower load torque; FE ``end="pinned", load="follower"``;
* (b) ``bearing="pinned"`` + axial (fixed-direction) load torque; FE ``load="axial"``;
* (c) ``bearing="cross"``: a second cardan cross to a load shaft on a fixed axis, the load
  torque on the load shaft; the shaft's end receives the Hooke joint's moment, on average
  semitangential; FE ``end="pinned", load="semitangential"`` (which has the first joint's
  2 Omega parts but not the second's);
* (d) ``bearing="fixed"`` (the case's springs and dampers) + follower, material damping
  zeta_m = 0.5 %; FE ``end="bearing"``, same zeta_m;
* (e) as (d) with zeta_m = 0.1 % (the FE's first-pair threshold is then between the two
  torques).

With a pinned end there is no bearing pair: the beam's orders start at 1 (first bending
pair); the FE's pair p is its at-rest modes 2p, 2p+1 (pair 0 = first bending pair for a
pinned end, the bearing pair for the bearing end).

Starts: an initial-velocity kick of the at-rest shapes of the first and second bending
pairs (:meth:`multibody.modal.LateralModes.kick`), plus a rigid tilt of 1e-6 rad (bearing
end only: a pinned end admits none). The torque ramp and the run length are per variant
(``RUNS``): the strongly damped variant (d) uses a short ramp and a short window and a
larger kick, so that the decaying pair stays above round-off through the fit.
Usage: ``python benchmarks/beam_load_types.py``.

Measured (one run, 423 s; first bending pair, growth per second, FE / beam):

| variant | Gamma 0.0008 | Gamma 0.0002 |
|---|---|---|
| (a) pinned + follower | +0.7401 / +0.7454 | +0.1865 / +0.1673 (fit bias: FE as fitted +0.166) |
| (b) pinned + axial | +0.7401 / +0.7454 | +0.1865 / +0.1674 (same) |
| (c) cross | 0.0000 / -0.0000 | 0.0000 / -0.0000 (neutral; pair 2 -0.003) |
| (d) fixed, zeta_m 0.5 % | -2.0929 / -2.0985 | -3.4887 / -3.2694 |
| (e) fixed, zeta_m 0.1 % | +0.6365 / +0.6494 | -0.7213 / -0.9118 |

Flutter appears and disappears where the FE says, in every row. At Gamma = 0.0002 with the
bearing end the rates differ by ~0.2 /s. Likely cause (not proven here): the fit window,
5.3 s, is shorter than two beat periods of the pair's x / y split (2 pi / (0.004 Omega0) =
5.5 s), and under torque the loaded modes mix the at-rest x and y shapes, so the pair's
at-rest modal energy beats; the validate growth check fits slow pairs over 22 s and there
agrees to 0.001 /s (zone I, Gamma = 0.0002, first pair -0.0301 against -0.0290 /s). The
second bending pair of (d) and (e) decays to round-off before the window (FE -35 and -6 /s):
its beam "rate" there is leakage, flagged round-off.
"""

from __future__ import annotations

import math
import time

from multibody import make_model
from multibody.modal import lateral_modes, run_growth
from multibody.simulate import default_settings, simulate
from reduced_models import make_model as make_reduced
from reduced_models.multipliers import multipliers
from ujoint.cases import load_case
from ujoint.models import EXUDYN_BEAM, FE

NU = 0.02
GAMMAS = (0.0008, 0.0002)
ELEMENTS = 16
FACTOR = 4
FE_ELEMENTS, FE_MODES = 16, 8
BENDING = (1, 2)  # beam orders of the first and second bending pairs

# label: (bearing, load_type, zeta_m, ramp seconds, run seconds, kick m, tilt rad)
RUNS = {
    "(a) pinned + follower": ("pinned", "follower", 0.0, 2.2, 8.0, 1e-8, 0.0),
    "(b) pinned + axial": ("pinned", "axial", 0.0, 2.2, 8.0, 1e-8, 0.0),
    "(c) cross (semitangential mean)": ("cross", None, 0.0, 2.2, 8.0, 1e-8, 0.0),
    "(d) fixed + follower, zeta_m 0.5 %": ("fixed", "follower", 0.005, 0.55, 3.5, 1e-5, 1e-6),
    "(e) fixed + follower, zeta_m 0.1 %": ("fixed", "follower", 0.001, 2.2, 8.0, 1e-7, 1e-6),
}


def reduced_growth(case, equivalent, gamma):
    """{beam order: FE growth per second} of the bending pairs (and the bearing pair)."""
    fe = make_reduced(FE, case, elements=FE_ELEMENTS, modes=FE_MODES, end=equivalent["end"],
                      load=equivalent["load"])
    # with material damping the highest retained modes decay by ~e^-60 per period: the
    # monodromy's determinant underflows the Liouville check, the multipliers are unaffected
    # (the same to 4 digits with 6 modes, where the check passes)
    engine = {"liouville_tol": None} if case.material_damping_ratio > 0 else {}
    r = multipliers(fe, NU, gamma, **engine)
    shift = 1 if equivalent["end"] == "pinned" else 0  # FE pair p = beam order p + shift
    out = {}
    for p in range(FE_MODES // 2):
        out[p + shift] = r.of_pair(p)
    return out


def beam_growth(case, bearing, load_type, ramp_s, seconds, kick, tilt, gamma):
    t_rev = 2.0 * math.pi / (NU * case.omega0)
    m = make_model(EXUDYN_BEAM, case, elements=ELEMENTS, bearing=bearing, load_type=load_type,
                   ramp_revolutions=ramp_s / t_rev)
    modes = lateral_modes(m)
    steps = FACTOR * default_settings(m, NU).steps_per_rev
    st = default_settings(m, NU, steps_per_rev=steps, samples_per_rev=steps)
    dv = modes.kick({("pair", k): kick for k in BENDING})
    wall = time.perf_counter()
    r = simulate(m, NU, gamma, seconds / t_rev, initial=(tilt, tilt), settings=st,
                 record_nodes=True, initial_velocity=dv)
    wall = time.perf_counter() - wall
    orders = [k for k in (0,) + BENDING if k in modes.pairs]
    return m, run_growth(modes, r, m, orders=orders), steps, wall


def mixing_bias(sigma, ramp_s, window):
    """What the pair-energy fit returns for an undamped isotropic pair whose two whirls grow
    and decay at +-sigma from equal starts (the kick): the slope of ``ln cosh(2 sigma (t -
    t_r / 2)) / 2`` over the window (the torque ramp counted as half its length). The fit of
    the pair's total energy sees the decaying whirl too, so it is below sigma when sigma
    times the window is not large (Gamma = 0.0002 at a pinned end: 0.166 for 0.1865)."""
    import numpy as np

    t = np.linspace(window[0], window[1], 2001)
    return float(np.polyfit(t, 0.5 * np.log(np.cosh(2.0 * sigma * (t - 0.5 * ramp_s))), 1)[0])


def cell(p):
    flag = " round-off" if p.roundoff else ""
    return (f"{p.rate_per_s:+.4f} (R2 {p.r2:.3f}, {p.amplitude_start:.1e} -> "
            f"{p.amplitude_end:.1e} m{flag})")


def verdict(fe, beam):
    if beam.roundoff:
        return "beam at round-off"
    tol = 0.05
    if fe > tol and beam.rate_per_s > tol:
        return "both grow"
    if fe < -tol and beam.rate_per_s < -tol:
        return "both decay"
    if abs(fe) <= tol and abs(beam.rate_per_s) <= tol:
        return "both neutral"
    return "DISAGREE"


def main():
    lab = load_case("lab").replace(alpha0=0.0, delta0=0.0)
    start = time.perf_counter()
    print(f"# Bending-pair growth per second, laboratory, straight joint, nu = {NU}, "
          f"{ELEMENTS} elements, {FACTOR}x the default step, every step sampled\n")
    print("FE: reduced_models fe, 16 elements, 8 modes, end/load from "
          "ExudynModel.reduced_equivalent(); verdict tolerance +-0.05 /s\n")
    print("| variant | Gamma | pair | FE /s | beam /s (R2, amplitude start -> end) | "
          "beam - FE | verdict | steps/rev | wall s |")
    print("|---|---|---|---|---|---|---|---|---|")
    notes = []
    for label, (bearing, load_type, zm, ramp_s, seconds, kick, tilt) in RUNS.items():
        case = lab.replace(material_damping_ratio=zm)
        for gamma in GAMMAS:
            m, g, steps, wall = beam_growth(case, bearing, load_type, ramp_s, seconds, kick,
                                            tilt, gamma)
            fe = reduced_growth(case, m.reduced_equivalent(), gamma)
            if bearing == "pinned" and zm == 0.0:
                notes.append(f"{label}, Gamma {gamma}: FE first pair {fe[1]:+.4f} /s as the "
                             f"pair-energy fit over {g[1].window_s[0]:.2f}-{g[1].window_s[1]:.2f}"
                             f" s would see it (growing and decaying whirl): "
                             f"{mixing_bias(fe[1], ramp_s, g[1].window_s):+.4f}; beam "
                             f"{g[1].rate_per_s:+.4f}")
            for k in sorted(g):
                name = "bearing" if k == 0 else f"bending {k}"
                print(f"| {label} | {gamma} | {name} | {fe[k]:+.4f} | {cell(g[k])} | "
                      f"{g[k].rate_per_s - fe[k]:+.4f} | {verdict(fe[k], g[k])} | {steps} | "
                      f"{wall:.0f} |", flush=True)
    print("\nBias of the pair-energy fit (isotropic pinned pairs):\n")
    for line in notes:
        print(f"* {line}")
    print(f"\ntotal wall time {time.perf_counter() - start:.0f} s")


if __name__ == "__main__":
    main()
