"""Wall time of the test suite, this tree against a baseline commit, in one run.

The baseline (``--baseline REV``, default ``HEAD~1``) is checked out in a temporary git
worktree and both trees run the README's test command (``python -m pytest -q``, its own
``addopts``: two xdist workers, the slow tier off) with this interpreter, one after the
other on an otherwise idle machine, each with a fresh pytest cache. Numba caches its
kernels beside their source, so each tree compiles its own on its first run: both pay
that (about a minute of the first run on a fresh machine); ``--repeat 2`` times the
second run of each instead. Prints both times, their ratio and the ten slowest tests of
this tree.

Run by hand:  python benchmarks/bench_suite.py [--baseline REV] [-k EXPR]
"""

import argparse
import os
import re
import subprocess
import sys
import time
from pathlib import Path

from trees import ROOT, baseline_tree


def run_suite(tree: Path, extra: list[str], must_pass: bool = True) -> tuple[float, str]:
    """The suite's wall time and output. A baseline may fail a few tests today (the
    libraries installed now are newer than the ones it passed with): it is still timed,
    and its result line printed; this tree must pass."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    cmd = [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *extra]
    t = time.perf_counter()
    p = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
    wall = time.perf_counter() - t
    tail = "\n".join(p.stdout.strip().splitlines()[-1:])
    if p.returncode not in (0, 5) and (must_pass or p.returncode != 1):
        raise SystemExit(f"{tree}: the suite failed (exit {p.returncode}): {tail}")
    return wall, p.stdout


def slowest(out: str) -> list[str]:
    return [line for line in out.splitlines() if re.match(r"^\s*[\d.]+s (call|setup)", line)][:10]


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", default="HEAD~1", help="the commit to compare with")
    ap.add_argument("-k", default=None, help="only the tests matching this pytest expression")
    ap.add_argument("--repeat", type=int, default=1, choices=(1, 2),
                    help="2: time each tree's second run (numba compiled)")
    a = ap.parse_args()
    extra = ["-k", a.k] if a.k else []
    with baseline_tree(a.baseline) as base:
        for _ in range(a.repeat):  # the last run of each counts
            t_base, out_base = run_suite(base, extra, must_pass=False)
            t_now, out = run_suite(ROOT, extra)
    print(f"baseline {a.baseline}: {t_base / 60:.1f} min  ({out_base.strip().splitlines()[-1]})")
    print(f"this tree:        {t_now / 60:.1f} min  (ratio {t_now / t_base:.2f}; "
          f"{out.strip().splitlines()[-1]})")
    print("slowest tests of this tree:")
    print("\n".join(slowest(out)))


if __name__ == "__main__":
    main()
