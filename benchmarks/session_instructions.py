"""Instructions a dashboard session costs the server, counted (not timed): old tree vs new.

    git worktree add /tmp/before <REV>
    python benchmarks/session_instructions.py [/tmp/before] [.] [--sessions 3]

These machines' speed varies about 5x from hour to hour, and a 10 % change in a session's
CPU time does not show in timings (``bench_session.py`` gave new/old 1.14 and 0.82 for the
same two trees in two runs a quarter of an hour apart). The number of instructions the CPU
executes does not depend on the machine's load: this script counts them with valgrind's
callgrind (``apt-get install valgrind``; about 40x slower than running natively, a few
minutes a tree).

A session here is what a page opening costs the server after its parts are prebuilt (the
pool of ``tire2d serve --prebuild``): ``Dashboard(query={}, parts=...)`` and its layout, the
Panel->Bokeh conversion (``get_root`` and ``add_root``) and the document as the server sends
it (the ``PULL-DOC-REPLY`` message's JSON). Each tree is run twice in fresh interpreters
(``PYTHONHASHSEED=0``, ``PYTHONMALLOC=malloc`` as ``tire2d serve``): both with ``--sessions`` + 1
prebuilt sets, once with one warm-up session, once with the warm-up and ``--sessions`` more;
the difference divided by ``--sessions`` is a session's instructions (imports, the prebuilt
sets and the first session's caches cancel out). Not counted: Bokeh's server bookkeeping,
the websocket, the browser's messages afterwards (``benchmarks/classroom.py`` has the whole
run, timed).
"""

from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from solver_instructions import compile_tree

WORKLOAD = r"""
import sys
import panel as pn
from bokeh.document import Document
from bokeh.protocol import Protocol
from panel.io.state import set_curdoc
pn.extension(notifications=False)
from app.dashboard import Dashboard, Parts
k, n = int(sys.argv[1]), int(sys.argv[2])
parts = [Parts() for _ in range(1 + n)]  # as many in both runs: only the k sessions differ
def session(p):
    doc = Document()
    with set_curdoc(doc):
        view = Dashboard(query={}, parts=p).__panel__()
        doc.add_root(view.get_root(doc))
    return Protocol().create("PULL-DOC-REPLY", "count", doc).content_json
session(parts.pop())
for _ in range(k):
    session(parts.pop())
"""


def instructions(tree: Path, sessions: int, sets: int) -> int:
    """Instructions of one run of :data:`WORKLOAD` in ``tree`` (callgrind's total): ``sets``
    + 1 prebuilt sets, a warm-up session and ``sessions`` more."""
    env = {
        "PYTHONPATH": str(tree),
        "PATH": os.environ.get("PATH", "/usr/bin:/bin"),
        "PYTHONHASHSEED": "0",
        "PYTHONMALLOC": "malloc",
        "OPENBLAS_NUM_THREADS": "1",
        "OMP_NUM_THREADS": "1",
    }
    with tempfile.TemporaryDirectory() as tmp:
        out = subprocess.run(
            [
                "valgrind",
                "--tool=callgrind",
                "--cache-sim=no",
                "--branch-sim=no",
                f"--callgrind-out-file={tmp}/callgrind.out",
                sys.executable,
                "-P",
                "-c",
                WORKLOAD,
                str(sessions),
                str(sets),
            ],
            cwd=tree,
            env=env,
            capture_output=True,
            text=True,
            check=True,
        )
    m = re.search(r"Collected : (\d+)", out.stderr)
    if m is None:
        raise RuntimeError(f"no instruction count from valgrind:\n{out.stderr[-2000:]}")
    return int(m.group(1))


def per_session(tree: Path, sessions: int) -> float:
    """Instructions of one session in ``tree``: two runs at once (one per CPU), the tree
    byte-compiled first (:func:`solver_instructions.compile_tree`)."""
    compile_tree(tree)
    with ThreadPoolExecutor(2) as pool:
        base, more = pool.map(lambda k: instructions(tree, k, sessions), (0, sessions))
    return (more - base) / sessions


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path, nargs="?", help="the tree before (optional)")
    parser.add_argument("new", type=Path, nargs="?", default=Path("."))
    parser.add_argument("--sessions", type=int, default=3, help="sessions counted per run")
    args = parser.parse_args()
    if shutil.which("valgrind") is None:
        print("valgrind is not installed (apt-get install valgrind)", file=sys.stderr)
        return 2
    trees = [t.resolve() for t in (args.old, args.new) if t is not None]
    counts = {tree: per_session(tree, args.sessions) for tree in trees}
    print(f"instructions per session ({args.sessions} sessions after a warm-up, callgrind)")
    for label, tree in zip(("old", "new") if len(trees) == 2 else ("tree",), trees, strict=True):
        print(f"  {label}: {counts[tree] / 1e9:.3f} G  ({tree})")
    if len(trees) == 2:
        print(f"  new / old: {counts[trees[1]] / counts[trees[0]]:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
