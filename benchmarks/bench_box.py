"""Solver cost over the whole allowed box, two source trees alternately in one run (issue 22).

    git worktree add --detach /tmp/old <REV>
    python benchmarks/bench_box.py /tmp/old . [--chunks 10] [--old-curve-every 5] [--cap 3]
    python benchmarks/bench_box.py /tmp/old . --presets-only [--chunks 10]

The designs are the 200 seeded random designs of the regression set
(tests/reference/box_regression.json, made by tests/reference/make_box_regression.py:
each input uniform over its ParamSpec range, in its logarithm where the spec is
logarithmic; F_p a fraction of P·b; θ_L uniform in 0.5°–20°).  For each design it measures
the CPU time of one solve at its θ_L and of the default 40-angle load curve, every solver
cache cleared first, in fresh processes pinned to one core; the designs are cut into chunks
and each chunk is measured by the old tree and the new one in turn, the order swapped every
chunk.  The old tree's load curves take up to minutes on stiff designs, so they are measured
on every ``--old-curve-every``-th design only and stopped after ``--cap`` seconds of wall time
(counted at the cap, and said so).  Then the presets, old and new alternately
(``--presets-only``: only these, in ``--chunks`` alternating runs; a minute, not an hour).

Figures are also given at the README's solver speed: scaled by 1.7 ms (the README's
``bench_solver.py`` solve of the 2 bar tire, today's code) over the old tree's time for the
same solve in this run.  Targets (issue 22): solve p99 ≤ 25 ms, max ≤ 100 ms; curve max
≤ 400 ms; the presets no slower than today.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

import numpy as np

README_SOLVE_MS = 1.7
DATA = Path(__file__).resolve().parents[1] / "tests" / "reference" / "box_regression.json"

MEASURE = r"""
import json, signal, sys, time
from tire2d_core import TireParams, load_curve, preset, solve
from tire2d_core.model.solver import clear_caches
job = json.loads(sys.stdin.read())
class Cap(Exception):
    pass
def on_alarm(*_):
    raise Cap()
signal.signal(signal.SIGALRM, on_alarm)
def cpu_s(fn, cap=None):
    clear_caches()
    c0 = time.process_time()
    if cap:
        signal.setitimer(signal.ITIMER_REAL, cap)
    try:
        fn()
        capped = False
    except Cap:
        capped = True
    except (ValueError, RuntimeError):
        capped = False  # a refused design counts with the time it took to say so
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
    return time.process_time() - c0, capped
out = {"solve": [], "curve": [], "presets": {}}
p2 = preset("thesis-2bar")
t_end = time.perf_counter() + 0.5
while time.perf_counter() < t_end:
    clear_caches(); solve(p2, 10.0); load_curve(p2)
for d in job["designs"]:
    p = TireParams(**d["params"])
    out["solve"].append(cpu_s(lambda: solve(p, d["theta_L_deg"]))[0])
    if d["curve"]:
        out["curve"].append(cpu_s(lambda: load_curve(p), job["cap"]))
    else:
        out["curve"].append(None)
if job["presets"]:
    for name in ("thesis-2bar", "thesis-0bar", "non-pneumatic"):
        q = preset(name)
        s = sorted(cpu_s(lambda: solve(q, 10.0))[0] for _ in range(15))
        c = sorted(cpu_s(lambda: load_curve(q))[0] for _ in range(5))
        out["presets"][name] = (s[len(s) // 2], c[len(c) // 2])
print(json.dumps(out))
"""


def _run(tree: Path, core: int, job: dict) -> dict:
    env = {"PYTHONPATH": str(tree), "PATH": os.environ.get("PATH", "/usr/bin:/bin")}
    env.update({k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")})
    out = subprocess.run(
        ["taskset", "-c", str(core), sys.executable, "-c", MEASURE],
        cwd=tree,
        env=env,
        input=json.dumps(job),
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout)


def _stats(ms: list[float]) -> str:
    a = np.asarray(ms)
    return f"{np.median(a):8.1f} {np.percentile(a, 99):8.1f} {a.max():9.1f}"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path)
    parser.add_argument("new", type=Path)
    parser.add_argument("--chunks", type=int, default=10)
    parser.add_argument("--old-curve-every", type=int, default=5)
    parser.add_argument("--cap", type=float, default=3.0, help="old tree's curve cap [s]")
    parser.add_argument("--core", type=int, default=max(os.sched_getaffinity(0)))
    parser.add_argument("--presets-only", action="store_true", help="skip the 200 designs")
    args = parser.parse_args()
    trees = {"old": args.old.resolve(), "new": args.new.resolve()}
    designs = [d for d in json.loads(DATA.read_text())["designs"] if d["label"].startswith("box-")]
    if args.presets_only:
        designs = []
    n = len(designs)
    times: dict[str, dict[str, list]] = {t: {"solve": [], "curve": []} for t in trees}
    for t in trees:
        times[t] = {"solve": [None] * n, "curve": [None] * n}
    presets: dict[str, list] = {"old": [], "new": []}
    bounds = np.linspace(0, n, args.chunks + 1).astype(int)
    for k, (lo, hi) in enumerate(zip(bounds[:-1], bounds[1:], strict=True)):
        order = ("old", "new") if k % 2 == 0 else ("new", "old")
        for name in order:
            job = {
                "designs": [
                    {
                        "params": d["params"],
                        "theta_L_deg": d["theta_L_deg"],
                        "curve": name == "new" or i % args.old_curve_every == 0,
                    }
                    for i, d in enumerate(designs[lo:hi], start=lo)
                ],
                "cap": args.cap if name == "old" else None,
                "presets": True,
            }
            res = _run(trees[name], args.core, job)
            times[name]["solve"][lo:hi] = res["solve"]
            times[name]["curve"][lo:hi] = res["curve"]
            presets[name].append(res["presets"])
        print(f"chunk {k + 1}/{args.chunks} done", file=sys.stderr, flush=True)
    load = os.getloadavg()[0]
    print(f"{n} designs, {args.chunks} chunks, old/new alternating, core {args.core}")
    print(f"load average at the end: {load:.2f} (2 cores)")
    print(f"old: {trees['old']}\nnew: {trees['new']}")
    med = {
        t: {name: statistics.median(r[name][0] for r in presets[t]) for name in presets[t][0]}
        for t in trees
    }
    scale = README_SOLVE_MS / (med["old"]["thesis-2bar"] * 1e3)  # medians are in s
    print(
        f"speed scale: README thesis-2bar solve {README_SOLVE_MS} ms / this run's old tree "
        f"{med['old']['thesis-2bar'] * 1e3:.2f} ms = {scale:.3f}\n"
    )
    if args.presets_only:
        _print_presets(presets, med)
        return
    sub = [i for i in range(n) if times["old"]["curve"][i] is not None]
    capped = sum(1 for i in sub if times["old"]["curve"][i][1])
    rows = []
    for t in trees:
        solve_ms = [x * 1e3 for x in times[t]["solve"]]
        curve_all = [c[0] * 1e3 for c in times[t]["curve"] if c is not None]
        curve_sub = [times[t]["curve"][i][0] * 1e3 for i in sub]
        rows.append((t, solve_ms, curve_all, curve_sub))
    print("CPU time [ms]                 median      p99       max")
    for t, solve_ms, curve_all, curve_sub in rows:
        print(f"{t} solve ({n} designs)      {_stats(solve_ms)}")
        if t == "new":
            print(f"{t} curve ({n} designs)      {_stats(curve_all)}")
        print(f"{t} curve ({len(sub)} of them)      {_stats(curve_sub)}")
    print(
        f"(old curves: every {args.old_curve_every}th design, stopped at {args.cap:g} s wall: "
        f"{capped} of {len(sub)} reached the cap and count as the CPU time they took)"
    )
    new_solve = np.asarray(rows[1][1]) * scale
    new_curve = np.asarray(rows[1][2]) * scale
    print(f"\nnew tree at the README's solver speed (× {scale:.3f}):")
    checks = [
        ("solve p99", np.percentile(new_solve, 99), 25.0),
        ("solve max", new_solve.max(), 100.0),
        ("curve max", new_curve.max(), 400.0),
    ]
    for what, value, target in checks:
        verdict = "met" if value <= target else "NOT met"
        print(f"  {what}: {value:7.1f} ms (target ≤ {target:g} ms) {verdict}")
    print(f"  solve median {np.median(new_solve):.1f} ms, curve median {np.median(new_curve):.1f}")
    _print_presets(presets, med)


def _print_presets(presets: dict[str, list], med: dict[str, dict[str, float]]) -> None:
    print("\npresets (medians over chunks of medians) old / new [ms], ratio new/old:")
    for name in med["old"]:
        so = med["old"][name] * 1e3
        sn = med["new"][name] * 1e3
        co = statistics.median(r[name][1] for r in presets["old"]) * 1e3
        cn = statistics.median(r[name][1] for r in presets["new"]) * 1e3
        print(
            f"  {name:<14} solve {so:6.2f} / {sn:6.2f} ({sn / so:4.2f})   "
            f"curve {co:7.1f} / {cn:7.1f} ({cn / co:4.2f})"
        )


if __name__ == "__main__":
    main()
