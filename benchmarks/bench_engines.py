"""Floquet engines at equal accuracy: decoupled monodromy (default), Hill's
method and the fixed-step DOP853 reference, in one run.

Accuracy: on a sample of each chart's points every method is compared with a converged
reference (decoupled engine with tol 1e-12, h_omega 0.15, 32 samples); all must be within
1e-8 in spectral radius (printed). Charts run through the sweep interface
(``chart(..., method=...)``, workers=2, no cache). The reference engine and Hill's method
are too slow for whole N >= 6 charts: they are timed on the sample and the chart time is
extrapolated (marked "~"); ratios are against the fixed-step engine measured in this run.

Run by hand:  python benchmarks/bench_engines.py [--quick]
"""

import argparse
import time

import numpy as np

from reduced_models import FlexibleLinear, make_model
from reduced_models import decoupled as dc
from reduced_models.floquet import monodromy
from reduced_models.hill import hill_floquet
from reduced_models.stability import chart, hill_system
from ujoint.cases import load_case
from ujoint.config import settings
from ujoint.models import FE


def grid(nu_range, g_range, m):
    G, N = np.meshgrid(np.linspace(*g_range, m), np.linspace(*nu_range, m), indexing="ij")
    return N.ravel(), G.ravel()


def reference(hs):
    return dc.monodromy_decoupled(hs, tol=1e-12, h_omega=0.15, n_samples=32,
                                  liouville_tol=None).spectral_radius


def timed(f):
    t = time.perf_counter()
    r = f()
    return r, time.perf_counter() - t


def chart_row(name, model, nu_range, g_range, m, n_sample, n_hill, rows):
    nus, gs = np.linspace(*nu_range, m), np.linspace(*g_range, m)
    with settings(workers=2, cache=False):
        ch, t_new = timed(lambda: chart(model, nus, gs, method="monodromy"))
    N, G = grid(nu_range, g_range, m)
    pick = np.unique(np.linspace(0, len(N) - 1, n_sample).astype(int))
    hs = hill_system(model, N[pick], G[pick])
    ref = reference(hs)
    e_new = np.max(np.abs(ch.spectral_radius.ravel()[pick] - ref))
    r_old, t_old = timed(lambda: monodromy(hs, h_omega=0.25, max_steps=10**6, liouville_tol=None))
    e_old = np.max(np.abs(r_old.spectral_radius - ref))
    ph = pick[:: max(1, len(pick) // n_hill)]
    hh = hill_system(model, N[ph], G[ph])
    r_h, t_h = timed(lambda: hill_floquet(hh, liouville_tol=None))
    e_h = np.max(np.abs(r_h.spectral_radius - reference(hh)))
    per_old, per_h = t_old / len(pick), t_h / len(ph)
    est_old, est_h = per_old * len(N) / 2, per_h * len(N) / 2  # 2 cores
    print(f"{name}: {m} x {m}")
    print(f"  monodromy (decoupled): {t_new:8.1f} s  |drho| {e_new:.1e}  estimate "
          f"{ch.error_estimate:.1e}  Liouville {ch.liouville_max:.1e}  block steps <= {ch.steps_max}")
    print(f"  dop853 (fixed step)  : ~{est_old:7.1f} s  |drho| {e_old:.1e}  "
          f"({len(pick)} points timed, h_omega 0.25, steps <= {r_old.steps.max()})")
    print(f"  hill                 : ~{est_h:7.1f} s  |drho| {e_h:.1e}  "
          f"({len(ph)} points timed, harmonics <= {r_h.steps.max()})")
    print(f"  ratio dop853 / monodromy {est_old / t_new:8.1f}x, hill / monodromy "
          f"{est_h / t_new:8.1f}x", flush=True)
    rows.append((name, t_new, est_old, est_h, e_new, e_old, e_h))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    lab = load_case("lab")
    m40 = 20 if args.quick else 40
    rows = []
    # warm-up (compilation)
    dc.monodromy_decoupled(hill_system(FlexibleLinear(lab, 2), [0.1], [0.0]))
    monodromy(hill_system(FlexibleLinear(lab, 2), [0.1], [0.0]))
    for terms, ns, nh in ((3, 40, 12), (6, 24, 6), (8, 16, 4)):
        chart_row(f"lab chart N = {terms}", FlexibleLinear(lab, terms), (0.02, 0.14),
                  (0.0, 0.0012), m40, ns, nh, rows)
    chart_row("lab chart FE 16 el / 8 modes", make_model(FE, lab, elements=16, modes=8),
              (0.02, 0.14), (0.0, 0.0012), m40, 24, 6, rows)

    m = 100 if args.quick else 300
    model = FlexibleLinear(lab, 6)
    with settings(workers=2, cache=False):
        ch, t6 = timed(lambda: chart(model, np.linspace(0.015, 0.15, m), np.linspace(0, 0.0012, m),
                                     method="monodromy"))
    N, G = grid((0.015, 0.15), (0.0, 0.0012), m)
    pick = np.unique(np.linspace(0, len(N) - 1, 24).astype(int))
    e6 = np.max(np.abs(ch.spectral_radius.ravel()[pick] - reference(hill_system(model, N[pick], G[pick]))))
    hs3 = hill_system(FlexibleLinear(lab, 3), N[pick], G[pick])
    _, t3 = timed(lambda: monodromy(hs3))
    est3 = t3 / len(pick) * len(N) / 2
    hs6 = hill_system(model, N[pick[::3]], G[pick[::3]])
    _, t6old = timed(lambda: monodromy(hs6, h_omega=0.25, max_steps=10**6, liouville_tol=None))
    est6 = t6old / len(pick[::3]) * len(N) / 2
    print(f"Fig 6 chart {m} x {m}, N = 6 (nu 0.015..0.15): monodromy {t6:.1f} s (|drho| {e6:.1e}, "
          f"estimate {ch.error_estimate:.1e}, Liouville {ch.liouville_max:.1e}); dop853 N = 6 "
          f"~{est6:.0f} s, dop853 N = 3 (today's engine) ~{est3:.0f} s (both extrapolated from "
          f"{len(pick)} / {len(pick[::3])} points, 2 cores); goal <= 60 s", flush=True)

    model = FlexibleLinear(lab, 8)
    for nu in (0.003, 0.02):
        hs = hill_system(model, [nu, nu], [0.0, 0.0008])
        ref = reference(hs)
        rn, tn = timed(lambda: dc.monodromy_decoupled(hs))
        ro, to = timed(lambda: monodromy(hs, h_omega=0.25, max_steps=10**6, liouville_tol=None))
        line = (f"N = 8, nu = {nu}: Gamma 0, 0.0008: rho {ref[0]:.10f} {ref[1]:.10f}; monodromy "
                f"{tn:.2f} s (|drho| {np.max(np.abs(rn.spectral_radius - ref)):.1e}, Liouville "
                f"{rn.liouville_error.max():.1e}); dop853 {to:.1f} s (|drho| "
                f"{np.max(np.abs(ro.spectral_radius - ref)):.1e}, steps {ro.steps.max()}, Liouville "
                f"{ro.liouville_error.max():.1e})")
        if nu >= 0.02:
            rh, th = timed(lambda: hill_floquet(hs, liouville_tol=None))
            line += (f"; hill {th:.1f} s (|drho| {np.max(np.abs(rh.spectral_radius - ref)):.1e},"
                     f" harmonics {rh.steps.max()})")
        print(line, flush=True)

    print("\n| chart | monodromy (decoupled) | dop853 | hill | dop853/monodromy | max |drho| new, dop853, hill |")
    print("|---|---|---|---|---|---|")
    for name, tn, to, th, en, eo, eh in rows:
        print(f"| {name} | {tn:.1f} s | ~{to:.0f} s | ~{th:.0f} s | {to / tn:.0f}x | "
              f"{en:.0e}, {eo:.0e}, {eh:.0e} |")


if __name__ == "__main__":
    main()
