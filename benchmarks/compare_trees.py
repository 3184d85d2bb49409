"""Solver speed of two source trees, measured alternately in one run (prints ratios).

    git worktree add /tmp/before <REV>
    python benchmarks/compare_trees.py /tmp/before . [--rounds 8]

These machines are shared and their speed changes from minute to minute, so a figure from one
run and a figure from another cannot be compared. This runs the same measurement on each tree
in turn, in fresh processes pinned to one core, swapping the order every round, and prints
the median over the rounds of each tree's median CPU time and the best CPU time of each, with
their ratios (new / old). Works on trees before and after the move into tire2d_core/model/.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

MEASURE = r"""
import json, time
from tire2d_core import load_curve, preset, solve
try:
    from tire2d_core.model.solver import clear_caches
except ImportError:  # a tree from before the layer folders
    from tire2d_core.solver import clear_caches
p, q = preset("thesis-2bar"), preset("thesis-0bar")
t_end = time.perf_counter() + 0.5
while time.perf_counter() < t_end:
    clear_caches(); solve(p, 10.0); load_curve(p)
def cpu_ms(fn, n):
    t = []
    for _ in range(n):
        clear_caches(); c0 = time.process_time(); fn(); t.append(time.process_time() - c0)
    t.sort()
    return t[0] * 1e3, t[len(t) // 2] * 1e3
print(json.dumps({
    "solve thesis-2bar 10 deg": cpu_ms(lambda: solve(p, 10.0), 31),
    "load_curve thesis-2bar 40 angles": cpu_ms(lambda: load_curve(p), 11),
    "load_curve thesis-0bar 40 angles": cpu_ms(lambda: load_curve(q), 5),
}))
"""


def _run(tree: Path, core: int) -> dict[str, list[float]]:
    env = {"PYTHONPATH": str(tree), "PATH": os.environ.get("PATH", "/usr/bin:/bin")}
    env.update({k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")})
    out = subprocess.run(
        ["taskset", "-c", str(core), sys.executable, "-c", MEASURE],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("--rounds", type=int, default=8)
    parser.add_argument("--core", type=int, default=max(os.sched_getaffinity(0)))
    args = parser.parse_args()
    trees = {"old": args.old.resolve(), "new": args.new.resolve()}
    results: dict[str, list[dict]] = {"old": [], "new": []}
    for k in range(args.rounds):
        order = ("old", "new") if k % 2 == 0 else ("new", "old")
        for name in order:
            results[name].append(_run(trees[name], args.core))
    load = os.getloadavg()[0]
    print(f"{args.rounds} rounds, alternating, core {args.core}; load average {load:.2f}")
    print(f"old: {trees['old']}\nnew: {trees['new']}")
    print(
        f"{'case':<34} {'median CPU old/new [ms]':>24} {'ratio':>6}"
        f" {'best old/new':>16} {'ratio':>6}"
    )
    for case in results["old"][0]:
        med = {n: statistics.median(r[case][1] for r in results[n]) for n in trees}
        best = {n: min(r[case][0] for r in results[n]) for n in trees}
        print(
            f"{case:<34} {med['old']:11.3f} {med['new']:11.3f} {med['new'] / med['old']:6.3f}"
            f" {best['old']:7.3f} {best['new']:8.3f} {best['new'] / best['old']:6.3f}"
        )


if __name__ == "__main__":
    main()
