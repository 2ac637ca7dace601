"""``ujoint design --case lab`` on a cold cache, against a baseline measured in the same run:
one stability chart of the same box (``ujoint chart``, 241 x 9 points), the unit of work a
grid search over one design variable would repeat per value.

    python benchmarks/bench_design.py [--case lab]

Prints both wall times and their ratio; the issue's target is under 2 minutes on 2 cores.
"""

import argparse
import subprocess
import sys
import tempfile
import time


def wall(args):
    t = time.perf_counter()
    subprocess.run([sys.executable, "-m", "ujoint", *args], check=True, capture_output=True)
    return time.perf_counter() - t


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--case", default="lab")
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as out:
        from comparisons import points
        from ujoint.cases import load_case

        lo, hi = points.operating_speeds(load_case(a.case))
        g = load_case(a.case).gamma_max
        base = wall(["chart", "--case", a.case, "--nu", f"{lo}:{hi}:241", "--gamma",
                     f"0:{g}:9", "--out", out, "--no-cache", "--quiet"])
        run = wall(["design", "--case", a.case, "--out", out, "--no-cache", "--quiet"])
    print(f"chart of the box (baseline): {base:7.1f} s")
    print(f"design --case {a.case}:        {run:7.1f} s  ({run / base:.1f} charts; "
          f"target < 120 s: {'met' if run < 120 else 'NOT met'})")


if __name__ == "__main__":
    main()
