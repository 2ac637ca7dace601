"""The beam's own instability under torque, at almost no speed (run by hand; ~3 minutes).

Laboratory case, straight joint, ``exudyn-beam`` with 16 elements, nu = 0.003
(Omega = 0.85 rad/s, so that rotation plays no part), 1e-5 rad start, 19 s. For each
torque group Gamma, with the case's bearing (kx = 25.2, ky = 7.7 N/m) and with an isotropic
one (ky = kx), the script prints:

* the growth rate per second, a straight-line fit of log(peak lateral displacement) in
  0.5 s windows after the 2-revolution torque ramp;
* the dominant frequency of the bearing-end response over the last 4 s, in units of
  Omega0 (the rigid-like bearing modes are at 0.067 and 0.120, the first bending pair at
  1.573 / 1.577; the resolution of the window is 0.006).

Then, for the reduced flexible model (N = 3) at nu = 0.02, the largest Floquet growth per
second among the multipliers whose eigenvector is dominated by the first Galerkin function
(the bearing modes) and by the second (the first bending pair), with and without the
bearing dampers.

docs/multibody.md, "The beam's own instability under torque", quotes the results. Usage:
``python benchmarks/beam_torque_flutter.py``.
"""

from __future__ import annotations

import math

import numpy as np

from comparisons.runs import Failed, Run, simulate_all
from multibody import make_model
from multibody.simulate import default_settings
from reduced_models import FlexibleLinear
from reduced_models.floquet import monodromy
from reduced_models.stability import hill_system
from ujoint.cases import load_case

NU, SECONDS = 0.003, 19.0
POINTS = [("laboratory", g) for g in (0.0002, 0.0004, 0.0005, 0.0006, 0.0008)]
POINTS += [("isotropic", g) for g in (0.0002, 0.0004)]


def growth_and_frequency(r, omega0):
    t = r.tau / (NU * omega0)
    lateral = np.hypot(r.outputs["U@1"], r.outputs["V@1"])
    ramp = 2.0 * 2.0 * math.pi / (NU * omega0)
    edges = np.arange(ramp + 0.5, t[-1], 0.5)
    windows = [(0.5 * (a + b), lateral[(t >= a) & (t < b)].max())
               for a, b in zip(edges[:-1], edges[1:])]
    tc, peak = np.array(windows).T
    growth = np.polyfit(tc, np.log(peak), 1)[0]
    late = t > t[-1] - 4.0
    u = r.outputs["U@1"][late] - np.mean(r.outputs["U@1"][late])
    f = np.fft.rfftfreq(len(u), t[1] - t[0])
    a = np.abs(np.fft.rfft(u * np.hanning(len(u))))
    return growth, 2.0 * math.pi * f[1 + np.argmax(a[1:])] / omega0


def reduced_growth_by_function(case, nu, gamma, terms=3):
    """Largest Floquet growth (1/s) per dominant Galerkin function (1-based)."""
    r = monodromy(hill_system(FlexibleLinear(case, terms), nu, gamma), keep_matrices=True)
    w, vec = np.linalg.eig(r.monodromy[0])
    n = 2 * terms
    best = {}
    for j in range(len(w)):
        share = np.abs(vec[:n, j]) ** 2
        share = share[:terms] + share[terms:]  # x and y planes together
        k = int(np.argmax(share)) + 1
        g = math.log(abs(w[j])) / r.period * nu * case.omega0
        best[k] = max(best.get(k, -math.inf), g)
    return best


def main():
    lab = load_case("lab").replace(alpha0=0.0, delta0=0.0)
    cases = {"laboratory": lab, "isotropic": lab.replace(ky=lab.kx)}
    runs = []
    for bearing, gamma in POINTS:
        m = make_model("exudyn-beam", cases[bearing], elements=16)
        steps = default_settings(m, NU).steps_per_rev
        runs.append(Run(m, NU, gamma, SECONDS * NU * lab.omega0 / (2.0 * math.pi), (1e-5, 0.0),
                        settings=default_settings(m, NU, samples_per_rev=steps // 4),
                        allow_failure=True))
    print("| bearing | Gamma | growth 1/s | dominant frequency / Omega0 |")
    print("|---|---|---|---|")
    for (bearing, gamma), r in zip(POINTS, simulate_all(runs, label="beam torque flutter")):
        if isinstance(r, Failed):
            print(f"| {bearing} | {gamma} | failed: {r.message} | |")
            continue
        g, f = growth_and_frequency(r, lab.omega0)
        print(f"| {bearing} | {gamma} | {g:.3f} | {f:.4f} |", flush=True)
    print("\nReduced flexible N = 3, nu = 0.02: largest growth 1/s by dominant Galerkin function")
    print("| bearing dampers | Gamma | function 1 (bearing modes) | function 2 (first bending pair) |")
    print("|---|---|---|---|")
    for label, case in (("as in the case", lab), ("removed", lab.replace(cx=0.0, cy=0.0))):
        for gamma in (0.0, 0.0008, 0.0016, 0.004):
            b = reduced_growth_by_function(case, 0.02, gamma)
            print(f"| {label} | {gamma} | {b[1]:+.4f} | {b[2]:+.4f} |")


if __name__ == "__main__":
    main()
