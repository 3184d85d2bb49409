"""Instructions of the presets' cold solves and load curves, counted (not timed): two trees.

    git worktree add --detach /tmp/old c1bf09b
    python benchmarks/solver_instructions.py /tmp/old . [--solves 10] [--curves 2]

A preset's solve takes 1.5-3 ms, and these shared machines' speed changes by 1.5-3x within
minutes: ``bench_box.py --presets-only`` gave 1.20 and 1.65 for the same two trees an hour
apart. The number of instructions does not depend on the machine's load. For each tree and
preset this runs a fresh interpreter under valgrind's cachegrind (``apt-get install
valgrind``; about 40x slower than natively) twice, with a warm-up solve (or curve) and with
the warm-up and N more, every solver cache cleared before each; the difference over N is one
cold solve's (or 40-angle curve's) instructions: imports and the warm-up cancel out. The
objects alive after the warm-up are frozen out of the collector (``gc.freeze``): otherwise
a full collection, which scans all of them, falls inside one run's N calls and not the
other's, and moved one solve's count by 1.5 M of 11 M between N = 10 and 20. Two runs go
at once (one per CPU): the counts do not depend on it, once the trees are byte-compiled
(:func:`compile_tree`).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

PRESETS = ("thesis-2bar", "thesis-0bar", "non-pneumatic")

WORKLOAD = r"""
import gc, sys
from tire2d_core import load_curve, preset, solve
from tire2d_core.model.solver import clear_caches
q = preset(sys.argv[1])
run = (lambda: solve(q, 10.0)) if sys.argv[2] == "solve" else (lambda: load_curve(q))
clear_caches()
run()
gc.collect()
gc.freeze()  # a full collection would scan every import's objects: millions of instructions
for _ in range(int(sys.argv[3])):
    clear_caches()
    run()
"""


def instructions(tree: Path, name: str, kind: str, n: int) -> int:
    """Instructions of one run of :data:`WORKLOAD` in ``tree``: a warm-up and n more."""
    env = {
        "PYTHONPATH": str(tree),
        "PATH": os.environ.get("PATH", "/usr/bin:/bin"),
        "PYTHONHASHSEED": "0",
        "OPENBLAS_NUM_THREADS": "1",
        "OMP_NUM_THREADS": "1",
    }
    out = subprocess.run(
        [
            "valgrind",
            "--tool=cachegrind",
            "--cache-sim=no",
            "--cachegrind-out-file=/dev/null",
            sys.executable,
            "-P",
            "-c",
            WORKLOAD,
            name,
            kind,
            str(n),
        ],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    m = re.search(r"I\s+refs:\s+([\d,]+)", out.stderr)
    if m is None:
        raise RuntimeError(f"no instruction count from valgrind:\n{out.stderr[-2000:]}")
    return int(m.group(1).replace(",", ""))


def compile_tree(tree: Path) -> None:
    """Byte-compile the tree's packages before two runs start at once: otherwise a source
    newer than its .pyc is compiled by whichever run imports it first, the other reads
    the fresh .pyc, and the difference of the two counts is off by the compilation (a
    3.3 M error in a 10.2 M solve, measured right after touching solver.py and ring.py)."""
    dirs = [str(tree / d) for d in ("tire2d_core", "app") if (tree / d).is_dir()]
    subprocess.run([sys.executable, "-m", "compileall", "-q", *dirs], check=True)


def per_call(tree: Path, name: str, kind: str, n: int) -> float:
    """Instructions of one cold solve or curve of preset ``name`` in ``tree``."""
    compile_tree(tree)
    with ThreadPoolExecutor(2) as pool:
        base, more = pool.map(lambda k: instructions(tree, name, kind, k), (0, n))
    return (more - base) / n


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path, nargs="?", default=Path("."))
    parser.add_argument("--solves", type=int, default=20, help="cold solves counted per run")
    parser.add_argument("--curves", type=int, default=2, help="cold curves counted per run")
    args = parser.parse_args()
    if shutil.which("valgrind") is None:
        print("valgrind is not installed (apt-get install valgrind)", file=sys.stderr)
        return 2
    old, new = args.old.resolve(), args.new.resolve()
    print(f"old: {old}\nnew: {new}")
    print("instructions per cold call (cachegrind), old / new [M], ratio new/old:")
    for name in PRESETS:
        line = f"  {name:14s}"
        for kind, n in (("solve", args.solves), ("curve", args.curves)):
            a, b = per_call(old, name, kind, n), per_call(new, name, kind, n)
            line += f" {kind} {a / 1e6:7.2f} / {b / 1e6:7.2f} ({b / a:.2f})"
        print(line, flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
