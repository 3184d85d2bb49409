"""Server CPU of one dashboard session: build, Panel→Bokeh, serialization; models. Old vs new.

    git worktree add /tmp/before <REV>
    python benchmarks/bench_session.py [/tmp/before] [--rounds 6] [--sessions 8]

A session is what a bare ``GET /`` makes the server do, in three parts timed apart (CPU):

- build: ``Dashboard()`` and its ``__panel__()`` (the URL's design, the Panel objects, the
  first solve and load curve);
- Panel→Bokeh: ``get_root`` on a fresh document and ``add_root`` (every Bokeh model made);
- serialization: the document as the server sends it to the browser, the ``PULL-DOC-REPLY``
  message's JSON (``Document.to_json`` and ``serialize_json``, as bokeh.server does).

Each tree is measured in fresh processes pinned to one core, alternating old/new
every round (these machines are shared; only figures from one run compare). In each process
the first session is reported apart (it fills the per-process caches: imports, the preset's
solution and curve, the teaching text); the medians are over the sessions after it. Prints CPU
medians, the models per session and the ratios new / old. Opening a study tab for the first
time is timed too (new tree: built then; old tree: built with the page, so ~0 here).
Both trees run with the allocator ``tire2d serve`` uses (``PYTHONMALLOC=malloc``, see
app/serve/memory.py) unless ``PYTHONMALLOC`` is set. Not in these figures: Bokeh's document
check (skipped by ``tire2d serve`` since issue 11) and the session's bookkeeping in the server;
``benchmarks/classroom.py`` has the whole cost.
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
import json, sys, time
import panel as pn
from bokeh.document import Document
from bokeh.protocol import Protocol
pn.extension(notifications=False)
from app.dashboard import Dashboard
n = int(sys.argv[1])
clock = time.process_time
def one():
    c0 = clock()
    d = Dashboard(query={})
    view = d.__panel__()
    c1 = clock()
    doc = Document()
    doc.add_root(view.get_root(doc))
    c2 = clock()
    sent = Protocol().create("PULL-DOC-REPLY", "bench", doc).content_json
    c3 = clock()
    models = len(doc.models)
    for title in ("Sensitivity", "Fit to data", "Design space"):
        d.tabs.active = d.tab_index(title)
    tabs = clock() - c3
    ms = lambda t: t * 1e3
    return {"build": ms(c1 - c0), "convert": ms(c2 - c1), "serialize": ms(c3 - c2),
            "total": ms(c3 - c0), "models": models, "kB": len(sent) / 1e3, "tabs": ms(tabs),
            "models_all_tabs": len(doc.models)}
first = one()
rest = [one() for _ in range(n)]
print(json.dumps({"first": first, "rest": rest}))
"""


#: the allocator of both trees' processes: $PYTHONMALLOC, else the one ``tire2d serve`` uses
#: (app/serve/memory.py: glibc's malloc, about 12 % slower to build a session than pymalloc)
ALLOCATOR = os.environ.get("PYTHONMALLOC", "malloc")


def _run(tree: Path, core: int, sessions: int) -> dict:
    env = {"PYTHONPATH": str(tree), "PATH": os.environ.get("PATH", "/usr/bin:/bin")}
    env.update({k: "1" for k in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")})
    env["PYTHONMALLOC"] = ALLOCATOR
    out = subprocess.run(
        ["taskset", "-c", str(core), sys.executable, "-c", MEASURE, str(sessions)],
        cwd=tree,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("old", type=Path, nargs="?", help="the tree before (optional)")
    parser.add_argument("new", type=Path, nargs="?", default=Path("."))
    parser.add_argument("--rounds", type=int, default=6)
    parser.add_argument("--sessions", type=int, default=8, help="sessions per process")
    parser.add_argument("--core", type=int, default=max(os.sched_getaffinity(0)))
    args = parser.parse_args()
    trees = {"new": args.new.resolve()}
    if args.old:
        trees = {"old": args.old.resolve(), **trees}
    results: dict[str, list[dict]] = {n: [] for n in trees}
    for k in range(args.rounds):
        order = list(trees) if k % 2 == 0 else list(reversed(trees))
        for name in order:
            results[name].append(_run(trees[name], args.core, args.sessions))
    print(
        f"{args.rounds} rounds x {args.sessions} sessions, alternating, core {args.core}; "
        f"PYTHONMALLOC={ALLOCATOR}; load average {os.getloadavg()[0]:.2f}"
    )
    rows = [
        ("session total, CPU median [ms]", "total"),
        ("  build (Dashboard, Panel) [ms]", "build"),
        ("  Panel→Bokeh (get_root) [ms]", "convert"),
        ("  serialization (JSON) [ms]", "serialize"),
        ("first session of a process [ms]", "first"),
        ("Bokeh models per session", "models"),
        ("document JSON [kB]", "kB"),
        ("opening the 3 study tabs [ms]", "tabs"),
        ("models with all tabs opened", "models_all_tabs"),
    ]
    summary = {}
    for name, runs in results.items():
        rest = [s for r in runs for s in r["rest"]]
        summary[name] = {k: statistics.median(s[k] for s in rest) for k in rest[0]}
        summary[name]["first"] = statistics.median(r["first"]["total"] for r in runs)
        print(f"{name}: {trees[name]}")
    head = f"{'':<34}" + "".join(f"{n:>10}" for n in trees)
    print(head + ("   new/old" if "old" in trees else ""))
    for label, key in rows:
        line = f"{label:<34}" + "".join(f"{summary[n][key]:10.1f}" for n in trees)
        if "old" in trees and summary["old"][key]:
            line += f"{summary['new'][key] / summary['old'][key]:10.3f}"
        print(line)


if __name__ == "__main__":
    main()
