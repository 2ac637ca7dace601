"""Sweep throughput and overhead, measured against the one-worker run.

Chart: the flexible model (N = 3) over the range of Fig 7, sized so that one worker takes
about a minute on this machine. Runs, each from an empty cache:

* 1 worker: this process, compiled kernel limited to one thread (the baseline);
* in-process, every thread of the compiled kernel (what a single call did before sweeps);
* a local pool of 2 worker processes (the default on 2 cores), one thread each;
* a Dask LocalCluster of 2 worker processes, one thread each;
* the pool again with the cache filled (a rerun).

Every run must give the baseline's spectral radii bit for bit. Overhead per task: a sweep
of trivial tasks through the pool and through Dask (wall time per task), and the pool's
start-up. Prints points per second and ratios against the baseline.

Run by hand:  python benchmarks/bench_sweep.py [--quick]
"""

import argparse
import tempfile
import time

import numpy as np

from reduced_models import FlexibleLinear
from reduced_models.stability import chart, chunk_points, floquet
from ujoint import config, sweep
from ujoint.cases import load_case


def _noop(xs):
    return list(xs)


def _warm(xs):
    """Import the models and load the compiled kernel in a worker (its start-up)."""
    model = FlexibleLinear(load_case("lab"), 3)
    floquet(model, np.linspace(0.7, 0.8, 8), 0.001)
    return list(xs)


def _timed(label, fn):
    t = time.perf_counter()
    out = fn()
    dt = time.perf_counter() - t
    return label, dt, out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="a 10x smaller chart")
    args = ap.parse_args()
    model = FlexibleLinear(load_case("lab"), 3)
    n_nu, n_g = (100, 100) if args.quick else (400, 370)
    nus, gammas = np.linspace(0.70, 0.86, n_nu), np.linspace(0.0, 0.0021, n_g)
    points = n_nu * n_g
    print(f"chart: flexible N = 3, {n_nu} x {n_g} = {points} points, "
          f"{config.available_cores()} cores")

    import numba

    threads = numba.get_num_threads()
    with config.settings(workers=1, progress=False):
        chart(model, nus[:4], gammas[:4])  # compile / load the kernel outside the timing
        numba.set_num_threads(1)
        base = _timed("1 worker (baseline)", lambda: chart(model, nus, gammas))
        numba.set_num_threads(threads)
        inproc = _timed(f"in-process, {threads} kernel threads", lambda: chart(model, nus, gammas))
    rows = [base, inproc]
    with config.settings(workers=2, progress=False):
        t = time.perf_counter()
        sweep.map(_warm, range(2), chunk=1)  # start the pool, import, load the kernel
        startup = time.perf_counter() - t
        rows.append(_timed("local pool, 2 workers", lambda: chart(model, nus, gammas)))
        n_tasks = 400
        t = time.perf_counter()
        sweep.map(_noop, range(n_tasks), chunk=1)
        pool_task = (time.perf_counter() - t) / n_tasks
        with tempfile.TemporaryDirectory() as d:
            with config.settings(cache=True, cache_dir=d):
                chart(model, nus, gammas)
                rows.append(_timed("local pool, cache filled", lambda: chart(model, nus, gammas)))

    from distributed import LocalCluster

    t = time.perf_counter()
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        cluster_up = time.perf_counter() - t
        try:
            with config.settings(scheduler=cluster.scheduler_address, progress=False):
                sweep.map(_warm, range(2), chunk=1)  # connect, warm the workers
                rows.append(_timed("Dask LocalCluster, 2 workers",
                                   lambda: chart(model, nus, gammas)))
                t = time.perf_counter()
                sweep.map(_noop, range(n_tasks), chunk=1)
                dask_task = (time.perf_counter() - t) / n_tasks
        finally:
            sweep.close_clients()

    ref = base[2].spectral_radius
    print(f"\n{'run':<40} {'wall s':>8} {'points/s':>10} {'vs 1 worker':>12} {'identical':>10}")
    for label, dt, out in rows:
        same = np.array_equal(out.spectral_radius, ref)
        print(f"{label:<40} {dt:8.2f} {points / dt:10.0f} {base[1] / dt:11.2f}x {str(same):>10}")
    two = next(dt for label, dt, _ in rows if label == "local pool, 2 workers")
    print(f"\nscaling efficiency with 2 workers: {base[1] / two / 2:.0%} "
          f"(goal: 1.8x, i.e. 90 %)")
    print(f"overhead per task: local pool {1e3 * pool_task:.2f} ms, Dask {1e3 * dask_task:.2f} ms;"
          f" pool start-up (with imports) {startup:.2f} s, LocalCluster start-up {cluster_up:.2f} s;"
          f" chunks of this chart: {-(-points // chunk_points(model.n_dof))}")


if __name__ == "__main__":
    main()
