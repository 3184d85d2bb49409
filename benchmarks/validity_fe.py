"""Choose the validity thresholds from evidence: the analytical model against the geometrically
nonlinear FE over seeded random designs in the whole allowed box (issue 22).

    python benchmarks/validity_fe.py [--n 150] [--seed 22] [--zero-pressure] [--timeout 90]
                                     [--jobs 1] [--records FILE] [--from FILE ...]

Each design: every input uniform over its ParamSpec range, in its logarithm where the spec is
logarithmic (from ``log_floor`` where the minimum is 0), linear otherwise; F_p = u·P·b with u
uniform in [0, 1]; θ_L uniform in [0.5°, 20°]. The analytical (P*-corrected, default) solution
at θ_L gives D and F; the FE (``tire2d_core.fe.fe_solve``: the springs as entered, 360 elements,
centre-line law — the same model, geometric nonlinearity the only difference) is solved at
that D. Each design runs in a child process killed after ``--timeout`` seconds (analytical and
FE together); designs whose analytical solve or FE fails, times out, or whose D is outside
the FE's (0, R/4] are counted separately. The FE mesh follows the design
(:func:`fe_elements`: 360–1440 elements, fine enough for the patch and the belt's fastest
decay). ``--records`` writes one JSON line per design; ``--from`` prints the table again from
such files with the current figures and thresholds (it re-solves the analytical model, not
the FE).

Printed: the confusion table of "warned" (any assumption warning) against the FE load's
relative difference |F_FE/F − 1| (> 20 %, 10–20 %, ≤ 10 %), then, per figure, how many designs
it alone warns and the range of its values among designs that agree / differ.
"""

from __future__ import annotations

import argparse
import json
import math
import multiprocessing as mp
import sys
import time

import numpy as np

from tire2d_core import TireParams, parameter_specs
from tire2d_core.model.validity import THRESHOLDS, Validity, validity_checks

THETA_RANGE_DEG = (0.5, 20.0)
#: Most FE elements on the half ring (cost: about 1 min per design at 1440 on one core).
MAX_ELEMENTS = 1440


def sample_designs(
    n: int, seed: int, zero_pressure: bool = False
) -> list[tuple[dict[str, float], float]]:
    """``n`` (params, θ_L [deg]) pairs, reproducible from ``seed``; ``zero_pressure``: the
    box's P = 0 face (F_p = 0), where the membrane term of the P* correction is not positive
    and the structural figures alone decide."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        values: dict[str, float] = {}
        for s in parameter_specs():
            u = rng.random()
            if s.name == "F_p":
                continue
            if s.log:
                lo = s.minimum if s.minimum > 0 else s.log_floor
                values[s.name] = float(math.exp(math.log(lo) + u * math.log(s.maximum / lo)))
            else:
                values[s.name] = float(s.minimum + u * (s.maximum - s.minimum))
        if zero_pressure:
            values["P"] = 0.0
        values["F_p"] = float(rng.random() * values["P"] * values["b"])
        theta = float(rng.uniform(*THETA_RANGE_DEG))
        out.append((values, theta))
    return out


def fe_elements(params: TireParams, theta_deg: float) -> int:
    """Elements on the half ring: at least 360 (0.5°), 8 across the half patch, and one per
    unit of the fastest decay of the belt's equations (exp(−1) per element), at most 1440."""
    from tire2d_core.model.ring import loaded_ring

    growth = max(p.growth for p in loaded_ring(params).props.values())  # [1/rad]
    n = max(360.0, 8.0 * 180.0 / theta_deg, math.pi * growth)
    return int(min(MAX_ELEMENTS, 4 * math.ceil(n / 4)))


def _one(values: dict[str, float], theta_deg: float, queue: mp.Queue) -> None:
    from tire2d_core.errors import InputError
    from tire2d_core.fe import fe_solve, max_deflection
    from tire2d_core.model.solver import solve

    rec: dict = {"params": values, "theta_L_deg": theta_deg}
    t0 = time.perf_counter()
    try:
        params = TireParams(**values)
        sol = solve(params, theta_deg, n_theta=73)
    except Exception as exc:  # noqa: BLE001 - a benchmark records every failure
        rec.update(status="analytical failed", error=f"{type(exc).__name__}: {exc}")
        queue.put(rec)
        return
    rec.update(
        t_analytical=time.perf_counter() - t0,
        load=sol.load,
        load_structural=sol.load_structural,
        deflection=sol.deflection,
        validity=sol.validity.to_dict(),
        warnings=list(sol.assumption_warnings),
    )
    if not 0.0 < sol.deflection <= max_deflection(params):
        rec.update(status="D outside the FE's range")
        queue.put(rec)
        return
    t1 = time.perf_counter()
    n = fe_elements(params, theta_deg)
    rec["n_elements"] = n
    try:
        fe = fe_solve(params, sol.deflection, n_elements=n)
    except InputError as exc:
        rec.update(status="FE refuses the design", error=str(exc))
        queue.put(rec)
        return
    except Exception as exc:  # noqa: BLE001
        rec.update(status="FE did not converge", error=f"{type(exc).__name__}: {exc}")
        queue.put(rec)
        return
    rec.update(status="ok", load_fe=fe.load, t_fe=time.perf_counter() - t1)
    queue.put(rec)


def run_designs(designs, timeout: float, jobs: int, records: str | None) -> list[dict]:
    ctx = mp.get_context("fork")
    queue: mp.Queue = ctx.Queue()
    pending = list(enumerate(designs))
    running: dict[int, tuple[mp.Process, float]] = {}
    results: dict[int, dict] = {}
    sink = open(records, "w") if records else None  # noqa: SIM115
    try:
        while pending or running:
            while pending and len(running) < jobs:
                i, (values, theta) = pending.pop(0)
                proc = ctx.Process(target=_one, args=(values, theta, queue))
                proc.start()
                running[i] = (proc, time.monotonic())
            time.sleep(0.05)
            while not queue.empty():
                rec = queue.get()
                i = next(
                    k
                    for k, (v, t) in enumerate(designs)
                    if v == rec["params"] and t == rec["theta_L_deg"]
                )
                results[i] = rec
            for i, (proc, start) in list(running.items()):
                if i in results:
                    proc.join()
                    del running[i]
                elif time.monotonic() - start > timeout:
                    proc.kill()
                    proc.join()
                    values, theta = designs[i]
                    results[i] = {
                        "params": values,
                        "theta_L_deg": theta,
                        "status": f"stopped after {timeout:g} s",
                    }
                    del running[i]
                elif not proc.is_alive() and queue.empty():
                    proc.join()
                    values, theta = designs[i]
                    results[i] = {"params": values, "theta_L_deg": theta, "status": "crashed"}
                    del running[i]
                else:
                    continue
                rec = results[i]
                print(f"{len(results):4d}/{len(designs)} #{i}: {_line(rec)}", file=sys.stderr)
                if sink:
                    sink.write(json.dumps({"index": i, **rec}) + "\n")
                    sink.flush()
    finally:
        if sink:
            sink.close()
    return [results[i] for i in range(len(designs))]


def _line(rec: dict) -> str:
    if rec["status"] != "ok":
        return rec["status"]
    return f"F = {rec['load']:.4g} N, FE {rec['load_fe']:.4g} N ({_diff(rec):+.1%})"


def _diff(rec: dict) -> float:
    F = rec["load"]
    return rec["load_fe"] / F - 1.0 if F > 0 else math.inf


def _validity(rec: dict) -> Validity:
    v = dict(rec["validity"])
    for k, x in v.items():
        if x is None:
            v[k] = math.nan
    return Validity(**v)


def refresh(recs: list[dict]) -> None:
    """Recompute each solved record's figures and warnings with the current code (the FE
    loads are what is expensive; the figures take a solve)."""
    from tire2d_core.model.solver import solve

    for r in recs:
        if "validity" in r:
            sol = solve(TireParams(**r["params"]), r["theta_L_deg"], n_theta=73)
            r["validity"] = sol.validity.to_dict()
            r["warnings"] = list(sol.assumption_warnings)


def report(recs: list[dict]) -> None:
    ok = [r for r in recs if r["status"] == "ok"]
    others: dict[str, int] = {}
    for r in recs:
        if r["status"] != "ok":
            key = r["status"]
            if "validity" in r:
                key += " (warned)" if validity_checks(_validity(r)) else " (not warned)"
            others[key] = others.get(key, 0) + 1
    cells = {(w, c): 0 for w in (True, False) for c in (">20", "10-20", "<=10")}
    for r in ok:
        d = abs(_diff(r))
        col = ">20" if d > 0.2 else ("10-20" if d > 0.1 else "<=10")
        cells[(bool(validity_checks(_validity(r))), col)] += 1
    print(f"designs: {len(recs)}; FE compared: {len(ok)}")
    print("thresholds:", ", ".join(f"{k} {v:g}" for k, v in THRESHOLDS.items()))
    print()
    print("| | FE differs > 20 % | 10–20 % | ≤ 10 % | total |")
    print("|---|---|---|---|---|")
    for w, name in ((True, "warned"), (False, "not warned")):
        row = [cells[(w, c)] for c in (">20", "10-20", "<=10")]
        print(f"| {name} | {row[0]} | {row[1]} | {row[2]} | {sum(row)} |")
    warned = sum(cells[(True, c)] for c in (">20", "10-20", "<=10"))
    print()
    print(
        f"missed (differs > 20 %, not warned): {cells[(False, '>20')]}; "
        f"warned but within 10 %: {cells[(True, '<=10')]} of {warned} "
        f"({cells[(True, '<=10')] / max(warned, 1):.0%})"
    )
    print("not compared:", ", ".join(f"{k}: {v}" for k, v in sorted(others.items())) or "none")
    print()
    print("| figure | warns (alone) | range where FE within 10 % | range where FE differs > 20 % |")
    print("|---|---|---|---|")
    for key in (*THRESHOLDS, "min_contact_pressure", "contact_pressure_ratio", "load"):
        n_warn = n_alone = 0
        good, bad = [], []
        for r in ok:
            keys = [k for k, _ in validity_checks(_validity(r))]
            n_warn += key in keys
            n_alone += keys == [key]
            value = r["validity"][key]
            d = abs(_diff(r))
            if value is not None and not isinstance(value, bool):
                (good if d <= 0.1 else bad if d > 0.2 else []).append(value)
        rng = [f"{min(x):.3g} … {max(x):.3g}" if x else "—" for x in (good, bad)]
        print(f"| {key} | {n_warn} ({n_alone}) | {rng[0]} | {rng[1]} |")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=150)
    ap.add_argument("--seed", type=int, default=22)
    ap.add_argument("--timeout", type=float, default=90.0, help="per design [s]")
    ap.add_argument("--jobs", type=int, default=1, help="designs solved at once")
    ap.add_argument("--zero-pressure", action="store_true", help="sample with P = 0, F_p = 0")
    ap.add_argument("--records", help="write one JSON line per design to this file")
    ap.add_argument(
        "--from", dest="source", nargs="+", help="report from --records files (together)"
    )
    args = ap.parse_args(argv)
    if args.source:
        recs = []
        for name in args.source:
            with open(name) as f:
                recs += sorted(
                    (json.loads(line) for line in f if line.strip()), key=lambda r: r["index"]
                )
        refresh(recs)
    else:
        t0 = time.perf_counter()
        recs = run_designs(
            sample_designs(args.n, args.seed, args.zero_pressure),
            args.timeout,
            args.jobs,
            args.records,
        )
        print(f"wall time {time.perf_counter() - t0:.0f} s, per-design cap {args.timeout:g} s")
    report(recs)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
