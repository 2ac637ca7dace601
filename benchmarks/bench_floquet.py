"""The fixed-step Floquet engine (method="dop853", reduced_models/floquet.py) against the
baseline a user would write; the default engine is timed in bench_engines.py.

Baseline: scipy solve_ivp, DOP853, rtol 1e-10, atol 1e-12, one grid point at a time,
integrating the 2n x 2n fundamental matrix over one period. Both are checked against a
converged reference (engine with h_omega = 0.1): the spectral radius must agree within
1e-6. Prints points per second and the ratio, the 300 x 300 chart time over the range of
Fig 7 (flexible, N = 3), and the fraction of the machine's peak floating-point rate.

Run by hand:  python benchmarks/bench_floquet.py [--quick]
"""

import argparse
import time

import numpy as np
from scipy.integrate import solve_ivp

from reduced_models import FlexibleLinear, RigidLinear
from reduced_models.floquet import monodromy, step_counts
from reduced_models.stability import chart, hill_system
from ujoint.cases import load_case


def baseline_rho(model, nu, gamma):
    pc = model.coefficients(nu, gamma)
    n = pc.n_dof
    f = model.rhs(nu, gamma, columns=2 * n)
    Y0 = np.hstack([np.eye(2 * n), np.zeros((2 * n, 1))]).ravel()
    # forcing column is integrated too but ignored: keep the homogeneous part only
    sol = solve_ivp(lambda t, y: f(t, y) - _forcing(pc, t, n), (0, np.pi), Y0, method="DOP853",
                    rtol=1e-10, atol=1e-12)
    S = sol.y[:, -1].reshape(2 * n, 2 * n + 1)[:, :-1]
    return np.max(np.abs(np.linalg.eigvals(S)))


def _forcing(pc, t, n):
    g = np.zeros((2 * n, 2 * n + 1))
    g[:, -1] = pc.forcing_state(t)
    return g.ravel()


def matmul_peak_gflops():
    """Measured peak: a large double-precision matrix product (BLAS, all threads)."""
    a = np.random.rand(2000, 2000)
    a @ a
    t = time.perf_counter()
    for _ in range(3):
        a @ a
    return 3 * 2 * 2000**3 / (time.perf_counter() - t) / 1e9


def engine_flops(sys, steps):
    """Floating-point operations of one monodromy run (steps per point), dominant terms:
    per stage K Z1 and C Z2 (2 n^2 2n each, times 2 for multiply-add), the assembly of K
    and C, and the Nystrom stage combinations (about 2 x 66 axpy of n x 2n per step)."""
    nK, P, n, _ = sys.K.shape
    nC = sys.C.shape[0]
    per_stage = 2 * (2 * n * n * 2 * n) + 2 * n * n * (nK + nC)
    combine = 2 * 66 * 2 * (n * 2 * n)
    return float(np.sum(steps)) * (12 * per_stage + combine)


def compare(name, model, nu_range, gamma_range, grid, n_base):
    """Engine on a grid x grid chart-like batch; baseline on n_base points of that grid."""
    G, N = np.meshgrid(np.linspace(*gamma_range, grid), np.linspace(*nu_range, grid), indexing="ij")
    nus, gs = N.ravel(), G.ravel()
    sample = np.random.default_rng(1).choice(len(nus), n_base, replace=False)
    sys = hill_system(model, nus, gs)
    monodromy(sys.take(sample))  # warm-up
    t = time.perf_counter()
    eng = monodromy(sys)
    te = time.perf_counter() - t
    t = time.perf_counter()
    base = np.array([baseline_rho(model, nus[i], gs[i]) for i in sample])
    tb = time.perf_counter() - t
    ref = monodromy(sys.take(sample), h_omega=0.1, n_check=0).spectral_radius
    eb = np.max(np.abs(base - ref))
    ee = np.max(np.abs(eng.spectral_radius[sample] - ref))
    rate_b, rate_e = n_base / tb, len(nus) / te
    print(f"{name}: engine on {grid} x {grid} grid, baseline on {n_base} of its points")
    print(f"  baseline solve_ivp DOP853: {rate_b:10.1f} points/s  (max |rho - ref| {eb:.1e})")
    print(f"  engine                   : {rate_e:10.1f} points/s  (max |rho - ref| {ee:.1e},"
          f" estimate {eng.error_estimate:.1e}, Liouville {eng.liouville_error.max():.1e})")
    print(f"  ratio engine / baseline  : {rate_e / rate_b:10.1f}x")
    return eng, te


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="smaller samples")
    args = ap.parse_args()
    lab = load_case("lab")
    g, nb = (60, 30) if args.quick else (200, 100)
    compare("laboratory rigid (Fig 5 range)", RigidLinear(lab), (0.015, 0.15), (0.0, 0.0012), g, nb)
    compare("laboratory flexible N = 3 (Fig 7 range)", FlexibleLinear(lab, 3), (0.70, 0.86),
            (0.0, 0.0021), g // 2, nb // 2)

    m = 100 if args.quick else 300
    model = FlexibleLinear(lab, 3)
    t = time.perf_counter()
    ch = chart(model, np.linspace(0.70, 0.86, m), np.linspace(0.0, 0.0021, m), method="dop853")
    tc = time.perf_counter() - t
    print(f"chart {m} x {m}, flexible N = 3, Fig 7 range: {tc:.1f} s "
          f"(steps <= {ch.steps_max}, error estimate {ch.error_estimate:.1e}, "
          f"Liouville max {ch.liouville_max:.1e})")
    G, N = np.meshgrid(np.linspace(0.0, 0.0021, m), np.linspace(0.70, 0.86, m), indexing="ij")
    sys = hill_system(model, N.ravel(), G.ravel())
    flops = engine_flops(sys, step_counts(sys))
    peak = matmul_peak_gflops()
    print(f"engine rate {flops / tc / 1e9:.2f} GFLOP/s (counted work / chart time); "
          f"machine peak (2000 x 2000 DGEMM) {peak:.1f} GFLOP/s: fraction {flops / tc / 1e9 / peak:.1%}")


if __name__ == "__main__":
    main()
