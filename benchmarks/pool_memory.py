"""Memory of the prebuild pool: resident memory per ready set (``app.dashboard.Parts``).

    python benchmarks/pool_memory.py [--sets 30]

In a fresh process with the allocator ``tire2d serve`` uses (``PYTHONMALLOC=malloc``, unless
set): one page and one set are built first (the process's imports and caches), then RSS is
read before and after ``--sets`` sets, each time after ``app.serve.memory.release`` (garbage
collected, free pages returned), and once more after they are dropped. Prints MiB per set.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
from pathlib import Path

MEASURE = r"""
import sys
import panel as pn
pn.extension(notifications=False)
from app.dashboard import Dashboard, Parts
from app.serve.memory import release
def rss():
    for line in open("/proc/self/status"):
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024
Dashboard(query={}).__panel__()
Parts()
release()
r0 = rss()
n = int(sys.argv[1])
sets = [Parts() for _ in range(n)]
release()
r1 = rss()
del sets
release()
print(f"{n} sets: RSS {r0:.1f} -> {r1:.1f} MiB, {(r1 - r0) / n:.2f} MiB per set; "
      f"{rss():.1f} MiB after dropping them")
"""


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sets", type=int, default=30)
    args = ap.parse_args()
    tree = Path(__file__).resolve().parent.parent
    env = {**os.environ, "PYTHONPATH": str(tree), "OPENBLAS_NUM_THREADS": "1"}
    env.setdefault("PYTHONMALLOC", "malloc")
    print(f"PYTHONMALLOC={env['PYTHONMALLOC']}", flush=True)
    subprocess.run([sys.executable, "-c", MEASURE, str(args.sets)], cwd=tree, env=env, check=True)


if __name__ == "__main__":
    main()
