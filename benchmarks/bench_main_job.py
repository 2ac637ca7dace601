"""Wall time of the main job, ``ujoint validate --case lab``, this tree against a baseline
commit, in one run.

The baseline (``--baseline REV``) is checked out in a temporary git worktree; both trees
run the README's main-job command with this interpreter, one after the other on an
otherwise idle machine, each with its own empty result cache (cold: nothing reused) and
every core. Numba caches its kernels beside their source, so each tree compiles its own
on its first run: both pay that. Prints each tree's wall time, their ratio, the checks'
verdicts and each check's own seconds (from its results.json), and exits 1 when a check
of this tree does not pass.

Run by hand:  python benchmarks/bench_main_job.py --baseline REV [--case lab] [--extra ARG]
[--keep DIR]
(``--extra --thorough`` times this tree's second-opinion run instead).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from trees import ROOT, baseline_tree


def main_job(tree: Path, case: str, extra: list[str], keep: Path | None = None) -> tuple[float, dict]:
    with tempfile.TemporaryDirectory() as tmp:
        out, cache = keep or Path(tmp) / "out", Path(tmp) / "cache"
        env = {**os.environ, "PYTHONPATH": str(tree)}
        cmd = [sys.executable, "-m", "ujoint", "validate", "--case", case, "--out", str(out),
               "--cache-dir", str(cache), "--quiet", *extra]
        t = time.perf_counter()
        p = subprocess.run(cmd, cwd=tree, env=env, capture_output=True, text=True)
        wall = time.perf_counter() - t
        doc = json.loads((out / "results.json").read_text()) if (out / "results.json").exists() else {}
    if not doc:
        raise SystemExit(f"{tree}: the main job wrote no results (exit {p.returncode}): "
                         f"{p.stderr.strip().splitlines()[-1:] if p.stderr else ''}")
    return wall, doc


def table(doc: dict) -> str:
    return "\n".join(f"  {c['name']:<13} {c['status']:<15} {c['seconds']:7.0f} s"
                     for c in doc["checks"])


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", required=True, help="the commit to compare with")
    ap.add_argument("--case", default="lab")
    ap.add_argument("--extra", action="append", default=[],
                    help="an argument added to this tree's command (repeatable)")
    ap.add_argument("--keep", type=Path, default=None,
                    help="write this tree's report, results and figures here")
    a = ap.parse_args()
    with baseline_tree(a.baseline) as base:
        t_base, d_base = main_job(base, a.case, [])
    t_now, d_now = main_job(ROOT, a.case, a.extra, a.keep)
    print(f"baseline {a.baseline}: {t_base / 60:.1f} min")
    print(table(d_base))
    print(f"this tree{' ' + ' '.join(a.extra) if a.extra else ''}: {t_now / 60:.1f} min "
          f"(ratio {t_now / t_base:.2f})")
    print(table(d_now))
    bad = [c["name"] for c in d_now["checks"] if c["status"] not in ("pass", "not applicable")]
    if bad:
        raise SystemExit(f"this tree: checks that did not pass: {', '.join(bad)}")


if __name__ == "__main__":
    main()
