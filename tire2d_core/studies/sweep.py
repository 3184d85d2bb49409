"""Design-space sweeps: many designs, one load–deflection curve each, to a Parquet file.

::

    from tire2d_core.studies.sweep import DesignTable, SweepSettings, run_sweep

    designs = DesignTable.from_spec({"method": "lhs", "n": 1000, "seed": 1,
                                     "ranges": {"EI": {"min": 1, "max": 50},
                                                "P": {"min": 1e5, "max": 3e5}}})
    report = run_sweep(designs, "study.parquet",
                       SweepSettings(deflections_m=(0.01, 0.02), load_N=3000.0))

Designs come from a sampling spec (:mod:`tire2d_core.studies.sampling`), a CSV file
(:meth:`DesignTable.from_csv`) or a list of :class:`TireParams`. What is computed per design is
in :mod:`tire2d_core.studies.sweep_outputs`; the output has one row per design, in input order:
``design`` (0-based index), the carried CSV columns, the ten inputs (SI, under the
:class:`TireParams` names), the outputs (the validity figures among them), ``status``
(``"ok"``/``"error"``), ``error`` (the message, empty when ok), ``warnings`` and
``assumption_warnings`` (where the model's assumptions do not hold; empty when they do).

Work goes in chunks of designs: in this process (``jobs=1``), over all cores with a process
pool (default), or on a Dask cluster (``scheduler=``, ``workers=`` or ``client=``). Every
finished chunk is on disk at once (:mod:`tire2d_core.studies.sweep_store`), so a rerun skips it, a
dead worker's chunk is simply computed again, and the output holds each design exactly once.
"""

from __future__ import annotations

import collections
import contextlib
import hashlib
import json
import math
import os
import sys
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, TextIO

import numpy as np
import pyarrow as pa

from ..errors import InputError, SpecError, SweepError
from ..model.params import PRESETS, TireParams, parameter_specs, preset
from .sampling import SamplingSpec, parse_spec, sample_values
from .sweep_outputs import TEXT_COLUMNS, SweepSettings, evaluate_rows, output_names
from .sweep_store import FORMAT, ChunkStore, parts_dir_for, read_sweep_metadata

__all__ = [
    "DesignTable",
    "SweepSettings",
    "SweepReport",
    "run_sweep",
    "compute_chunk",
    "PARAM_NAMES",
    "DEFAULT_CHUNK_SIZE",
    "read_sweep_metadata",
    "parts_dir_for",
]

#: Input columns, in :func:`parameter_specs` order.
PARAM_NAMES: tuple[str, ...] = tuple(s.name for s in parameter_specs())
#: Designs per chunk (about 10 s of work for one core at ~50 designs/s).
DEFAULT_CHUNK_SIZE = 500
_STATUS_COLUMNS = TEXT_COLUMNS


# ---------------------------------------------------------------------------- designs


@dataclass(frozen=True, eq=False)
class DesignTable:
    """The designs of a sweep, in order.

    Attributes
    ----------
    values : ndarray
        (n, 10) SI values in :data:`PARAM_NAMES` order (a NaN is recorded as that design's
        error, e.g. from an empty CSV cell).
    carried : pyarrow.Table or None
        Extra columns copied unchanged to the output (e.g. an ID), n rows.
    source : dict
        Where the designs came from (stored in the output's metadata).
    """

    values: np.ndarray
    carried: pa.Table | None = None
    source: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        v = np.ascontiguousarray(self.values, dtype=np.float64)
        if v.ndim != 2 or v.shape[1] != len(PARAM_NAMES):
            raise SpecError(f"designs must be an (n, {len(PARAM_NAMES)}) array, got {v.shape}")
        if v.shape[0] == 0:
            raise SpecError("there are no designs to sweep")
        if self.carried is not None and self.carried.num_rows != v.shape[0]:
            raise SpecError("carried columns must have one row per design")
        v.flags.writeable = False
        object.__setattr__(self, "values", v)

    def __len__(self) -> int:
        return self.values.shape[0]

    def params(self, i: int) -> TireParams:
        """Design i as :class:`TireParams` (raises ValueError if it is invalid)."""
        return TireParams(**dict(zip(PARAM_NAMES, self.values[i].tolist(), strict=True)))

    @classmethod
    def from_params(cls, designs: Iterable[TireParams]) -> DesignTable:
        """From a sequence of parameter sets."""
        rows = [[getattr(p, n) for n in PARAM_NAMES] for p in designs]
        return cls(
            np.array(rows, dtype=float).reshape(-1, len(PARAM_NAMES)), source={"kind": "params"}
        )

    @classmethod
    def from_spec(cls, spec: SamplingSpec | Mapping[str, Any]) -> DesignTable:
        """The designs of a sampling spec (a :class:`SamplingSpec` or its JSON data)."""
        if not isinstance(spec, SamplingSpec):
            spec = parse_spec(spec)
        return cls(sample_values(spec), source={"kind": "spec", "spec": spec.to_dict()})

    @classmethod
    def from_csv(
        cls, path: str | os.PathLike[str], base: str = "thesis-2bar", carry: Sequence[str] = ()
    ) -> DesignTable:
        """Designs from a CSV file with a header row.

        Columns named as :class:`TireParams` fields hold SI values; parameters without a
        column come from the preset ``base``; columns named in ``carry`` are copied to the
        output; any other column is an error (a misspelt parameter must not be ignored).
        An empty cell makes that design an error row. Raises :class:`SpecError`.
        """
        import pyarrow.csv as pacsv

        path = Path(path)
        if base not in PRESETS:
            raise SpecError(f"base = {base!r} is not a preset; choose one of {', '.join(PRESETS)}")
        try:
            table = pacsv.read_csv(
                path, convert_options=pacsv.ConvertOptions(strings_can_be_null=True)
            )
        except FileNotFoundError:
            raise SpecError(f"{path}: no such file") from None
        except OSError as e:
            raise SpecError(f"{path}: cannot read ({e})") from None
        except pa.ArrowInvalid as e:
            raise SpecError(f"{path}: not a readable CSV file ({e})") from None
        names = table.column_names
        if len(set(names)) != len(names):
            dup = sorted({n for n in names if names.count(n) > 1})
            raise SpecError(f"{path}: duplicate column(s) {dup}")
        reserved = {"design", *_STATUS_COLUMNS}
        carry = list(dict.fromkeys(carry))
        for c in carry:
            if c not in names:
                raise SpecError(f"{path}: no column {c!r} to carry; columns: {', '.join(names)}")
            if c in PARAM_NAMES or c in reserved:
                raise SpecError(
                    f"{path}: column {c!r} cannot be carried (it is an input or an "
                    "output column name)"
                )
        unknown = [n for n in names if n not in PARAM_NAMES and n not in carry]
        if unknown:
            raise SpecError(
                f"{path}: unknown column(s) {unknown}; parameter columns are "
                f"{', '.join(PARAM_NAMES)} (SI units); use --carry NAME (carry=) "
                "to copy other columns such as an ID to the output"
            )
        given = [n for n in PARAM_NAMES if n in names]
        if not given:
            raise SpecError(
                f"{path}: no parameter columns; name columns as {', '.join(PARAM_NAMES)} (SI units)"
            )
        if table.num_rows == 0:
            raise SpecError(f"{path}: no designs (the file has a header only)")
        b = preset(base)
        values = np.tile(np.array([getattr(b, n) for n in PARAM_NAMES]), (table.num_rows, 1))
        for n in given:
            values[:, PARAM_NAMES.index(n)] = _float_column(path, n, table.column(n))
        carried = table.select(carry) if carry else None
        return cls(
            values,
            carried,
            source={"kind": "csv", "path": str(path), "base": base, "columns": given},
        )


def _float_column(path: Path, name: str, column: pa.ChunkedArray) -> np.ndarray:
    """A CSV column as float64 (nulls → NaN); a non-number names its row."""
    import pyarrow.compute as pc

    try:
        col = pc.cast(column, pa.float64())
    except (pa.ArrowInvalid, pa.ArrowNotImplementedError):
        for i, v in enumerate(column.to_pylist()):
            if v is None:
                continue
            try:
                float(v)
            except (TypeError, ValueError):
                raise SpecError(
                    f"{path}: column {name}, data row {i + 1}: {v!r} is not a number (SI units)"
                ) from None
        raise SpecError(f"{path}: column {name} is not numeric") from None
    return col.to_numpy(zero_copy_only=False).astype(float)


# ---------------------------------------------------------------------------- one chunk


def compute_chunk(settings: SweepSettings, values: np.ndarray) -> dict[str, list]:
    """Outputs of one block of designs (rows of SI values in :data:`PARAM_NAMES` order).

    This is the task that runs in pool processes and on Dask workers; it never raises for a
    bad design (see :func:`tire2d_core.studies.sweep_outputs.evaluate_rows`).
    """
    return evaluate_rows(values, PARAM_NAMES, settings)


def _schema(designs: DesignTable, settings: SweepSettings) -> pa.Schema:
    fields = [pa.field("design", pa.int64())]
    if designs.carried is not None:
        fields += list(designs.carried.schema)
    fields += [pa.field(n, pa.float64()) for n in (*PARAM_NAMES, *output_names(settings))]
    fields += [pa.field(n, pa.string()) for n in _STATUS_COLUMNS]
    return pa.schema(fields)


def _chunk_table(
    designs: DesignTable, schema: pa.Schema, start: int, stop: int, outputs: Mapping[str, list]
) -> pa.Table:
    cols: dict[str, Any] = {"design": np.arange(start, stop, dtype=np.int64)}
    if designs.carried is not None:
        for n in designs.carried.column_names:
            cols[n] = designs.carried.column(n).slice(start, stop - start)
    for j, n in enumerate(PARAM_NAMES):
        cols[n] = designs.values[start:stop, j]
    cols.update(outputs)
    return pa.table({n: cols[n] for n in schema.names}, schema=schema)


def sweep_hash(designs: DesignTable, settings: SweepSettings) -> str:
    """SHA-256 over the designs and the settings: a sweep's identity for resuming."""
    h = hashlib.sha256()
    h.update(FORMAT.encode())
    h.update(json.dumps(settings.to_dict(), sort_keys=True).encode())
    h.update(np.ascontiguousarray(designs.values, dtype="<f8").tobytes())
    if designs.carried is not None:
        sink = pa.BufferOutputStream()
        with pa.ipc.new_stream(sink, designs.carried.schema) as w:
            w.write_table(designs.carried)
        h.update(sink.getvalue().to_pybytes())
    return h.hexdigest()


# ---------------------------------------------------------------------------- progress


class _Progress:
    """One line on stderr: chunks and designs done, designs/s of this run, time left."""

    def __init__(
        self, n_chunks: int, done: int, n_designs: int, enabled: bool, stream: TextIO | None = None
    ) -> None:
        self.n_chunks, self.done, self.n_designs = n_chunks, done, n_designs
        self.enabled = enabled
        self.stream = stream or sys.stderr
        self.tty = self.enabled and self.stream.isatty()
        self.t0 = time.perf_counter()
        self.designs_now = 0
        self.last = -math.inf
        self.todo_designs = 0

    def start(self, todo_designs: int) -> None:
        self.todo_designs = todo_designs
        if self.enabled and self.done:
            print(
                f"sweep: resuming, {self.done} of {self.n_chunks} chunks already done",
                file=self.stream,
            )
        self._show(force=True)

    def advance(self, designs: int) -> None:
        self.done += 1
        self.designs_now += designs
        self._show()

    def _show(self, force: bool = False, end: str = "") -> None:
        if not self.enabled:
            return
        now = time.perf_counter()
        if (
            not force
            and now - self.last < (0.2 if self.tty else 10.0)
            and self.done < self.n_chunks
        ):
            return
        self.last = now
        dt = now - self.t0
        rate = self.designs_now / dt if dt > 0 else 0.0
        left = (self.todo_designs - self.designs_now) / rate if rate > 0 else math.nan
        speed = "" if math.isnan(left) else f", {rate:.1f} designs/s, {left:.0f} s left"
        text = (
            f"sweep: {self.done}/{self.n_chunks} chunks "
            f"({100.0 * self.done / self.n_chunks:.0f} %){speed}"
        )
        if self.tty:
            self.stream.write("\r" + text.ljust(78) + end)
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def close(self) -> None:
        if self.tty:
            self._show(force=True, end="\n")


# ---------------------------------------------------------------------------- executors

_OnResult = Callable[[int, dict[str, list]], None]


def _run_serial(
    todo: Sequence[int],
    block: Callable[[int], np.ndarray],
    settings: SweepSettings,
    on_result: _OnResult,
) -> None:
    for k in todo:
        on_result(k, compute_chunk(settings, block(k)))


def _quiet_worker() -> None:
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C


def _stop_pool(pool: Any) -> None:
    pool.shutdown(wait=False, cancel_futures=True)
    stop = getattr(pool, "terminate_workers", None)  # Python ≥ 3.14
    if stop is not None:
        stop()
        return
    for proc in list((getattr(pool, "_processes", None) or {}).values()):
        with contextlib.suppress(Exception):
            proc.terminate()


def _run_pool(
    todo: Sequence[int],
    block: Callable[[int], np.ndarray],
    settings: SweepSettings,
    on_result: _OnResult,
    jobs: int,
    max_restarts: int = 3,
) -> int:
    """Chunks over ``jobs`` processes; a pool whose process died is replaced and the chunks
    it held are computed again (their results were never written). Returns the number of
    replacements."""
    import multiprocessing
    from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
    from concurrent.futures.process import BrokenProcessPool

    pending = collections.deque(todo)
    restarts = 0
    ctx = multiprocessing.get_context("spawn")
    while pending:
        pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_quiet_worker)
        inflight: dict[Any, int] = {}
        broken = False
        try:
            while (pending or inflight) and not broken:
                while pending and len(inflight) < 2 * jobs:
                    k = pending.popleft()
                    try:
                        inflight[pool.submit(compute_chunk, settings, block(k))] = k
                    except BrokenProcessPool:  # a process died since the last wait
                        pending.appendleft(k)
                        broken = True
                        break
                if broken:
                    break
                done, _ = wait(inflight, return_when=FIRST_COMPLETED)
                for f in done:
                    k = inflight.pop(f)
                    try:
                        result = f.result()
                    except BrokenProcessPool:
                        broken = True
                        pending.appendleft(k)
                        continue
                    on_result(k, result)
        except BaseException:
            _stop_pool(pool)
            raise
        if broken:
            pending.extendleft(sorted(inflight.values(), reverse=True))
            _stop_pool(pool)
            restarts += 1
            if restarts > max_restarts:
                raise SweepError(
                    f"worker processes died {restarts} times; finished chunks are "
                    "kept, rerun to resume"
                )
        else:
            pool.shutdown(wait=True)
    return restarts


def _run_dask(
    todo: Sequence[int],
    block: Callable[[int], np.ndarray],
    settings: SweepSettings,
    on_result: _OnResult,
    client: Any,
    key: str,
) -> None:
    """Chunks as Dask tasks, a window of about 4 per worker thread in flight. The scheduler
    re-runs the task of a worker that died; results come back here and are written here, so
    the workers need no shared file system."""
    from distributed import as_completed

    def threads() -> int:
        info = client.scheduler_info()
        return max(1, sum(w.get("nthreads", 1) for w in info.get("workers", {}).values()))

    queue = collections.deque(todo)
    chunk_of: dict[str, int] = {}
    ready = as_completed(loop=client.loop)
    window = 4 * threads()

    def submit() -> None:
        k = queue.popleft()
        fut = client.submit(
            compute_chunk, settings, block(k), key=f"{key}-chunk-{k:06d}", pure=False
        )
        chunk_of[fut.key] = k
        ready.add(fut)

    futures_live = 0
    while queue and futures_live < window:
        submit()
        futures_live += 1
    completed = 0
    try:
        for fut in ready:
            k = chunk_of.pop(fut.key)
            futures_live -= 1
            try:
                result = fut.result()
            except Exception as e:
                raise SweepError(
                    f"chunk {k} failed on the cluster ({type(e).__name__}: {e}); "
                    "finished chunks are kept, rerun to resume"
                ) from None
            fut.release()
            on_result(k, result)
            completed += 1
            if completed % 64 == 0:
                window = 4 * threads()
            while queue and futures_live < window:
                submit()
                futures_live += 1
    except BaseException:
        for fut in list(ready.futures):
            fut.cancel()
        raise


@contextlib.contextmanager
def _dask_client(client: Any, scheduler: str | None, workers: int | None):
    if client is not None:
        yield client
        return
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise SweepError(
            "a Dask cluster needs dask.distributed: pip install "
            "'tire2d[sweep]' (or 'dask[distributed]')"
        ) from None
    if scheduler is not None:
        try:
            c = Client(scheduler, timeout="20s")
        except (OSError, TimeoutError) as e:
            raise SweepError(f"cannot reach the Dask scheduler at {scheduler} ({e})") from None
        with c:
            yield c
        return
    import logging

    with (
        LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=None,
            silence_logs=logging.ERROR,
        ) as cluster,
        Client(cluster) as c,
    ):
        yield c


# ---------------------------------------------------------------------------- run


@dataclass(frozen=True)
class SweepReport:
    """What a :func:`run_sweep` did.

    Attributes
    ----------
    out : Path
        The output file.
    n_designs, n_chunks : int
        Size of the sweep.
    computed_chunks : tuple of int
        Chunks computed by this run, in the order they finished.
    skipped_chunks : int
        Chunks found finished on disk (a resumed run) and not computed again.
    computed_designs : int
        Designs computed by this run.
    n_errors : int
        Designs with status "error".
    elapsed_s : float
        Wall time of this run [s].
    executor : str
        ``"serial"``, ``"processes:N"`` or ``"dask:ADDRESS"``.
    pool_restarts : int
        Times the local process pool was replaced because a process died (Dask reschedules
        by itself and is not counted).
    n_warned : int
        Designs computed without error that have an ``assumption_warnings`` entry (outside
        the model's assumptions somewhere on their curve).
    """

    out: Path
    n_designs: int
    n_chunks: int
    computed_chunks: tuple[int, ...]
    skipped_chunks: int
    computed_designs: int
    n_errors: int
    elapsed_s: float
    executor: str
    pool_restarts: int = 0
    n_warned: int = 0

    @property
    def designs_per_s(self) -> float:
        """Designs computed per second of wall time by this run [1/s]."""
        if not self.computed_designs or self.elapsed_s <= 0:
            return math.nan
        return self.computed_designs / self.elapsed_s


def _default_jobs() -> int:
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1


@dataclass(frozen=True)
class _Executor:
    """Where the chunks are computed: local processes (``jobs``) or one Dask choice."""

    jobs: int | None
    scheduler: str | None
    workers: int | None
    client: Any

    @property
    def dask(self) -> bool:
        return any(v is not None for v in (self.scheduler, self.workers, self.client))


def _check_arguments(
    designs: DesignTable,
    out: str | os.PathLike[str],
    chunk_size: int,
    jobs: int | None,
    scheduler: str | None,
    workers: int | None,
    client: Any,
) -> tuple[Path, _Executor]:
    """The output path and the executor chosen; InputError names a bad argument, SweepError a
    missing output directory."""
    if not isinstance(designs, DesignTable):
        raise InputError("designs must be a DesignTable (from_spec, from_csv, from_params)")
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise InputError(f"chunk_size = {chunk_size!r} must be a positive integer")
    chosen = [
        name
        for name, v in (("scheduler", scheduler), ("workers", workers), ("client", client))
        if v is not None
    ]
    if len(chosen) > 1:
        raise InputError(f"give one of scheduler, workers, client (got {', '.join(chosen)})")
    if chosen and jobs is not None:
        raise InputError("jobs is for local processes; with a Dask cluster give its workers")
    if workers is not None and (
        isinstance(workers, bool) or not isinstance(workers, int) or workers < 1
    ):
        raise InputError(f"workers = {workers!r} must be a positive integer")
    if jobs is not None and (isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1):
        raise InputError(f"jobs = {jobs!r} must be a positive integer")
    out = Path(out)
    if not out.parent.is_dir():
        raise SweepError(f"{out.parent} is not a directory")
    return out, _Executor(jobs, scheduler, workers, client)


def run_sweep(
    designs: DesignTable,
    out: str | os.PathLike[str],
    settings: SweepSettings | None = None,
    *,
    chunk_size: int = DEFAULT_CHUNK_SIZE,
    jobs: int | None = None,
    scheduler: str | None = None,
    workers: int | None = None,
    client: Any = None,
    restart: bool = False,
    keep_parts: bool = False,
    progress: bool = True,
) -> SweepReport:
    """Compute every design and write the Parquet output (resuming a previous run).

    Parameters
    ----------
    designs : DesignTable
        The designs, in output order.
    out : path
        Output Parquet file; finished chunks go to ``OUT.parts/`` next to it.
    settings : SweepSettings
        What to compute per design (default :class:`SweepSettings()`).
    chunk_size : int
        Designs per chunk (the unit of work, of resuming and of rescheduling).
    jobs : int or None
        Local processes (default: all cores); 1 runs in this process.
    scheduler : str or None
        Address of a running Dask scheduler (``tcp://host:port``); its workers need tire2d
        installed.
    workers : int or None
        Start a local Dask cluster with this many worker processes.
    client : distributed.Client or None
        Use this Dask client.
    restart : bool
        Discard finished chunks and output of a previous (possibly different) sweep at ``out``.
    keep_parts : bool
        Keep ``OUT.parts/`` after writing the output (default: removed).
    progress : bool
        Progress line on stderr.

    Raises
    ------
    SweepError
        The parts directory or output belongs to another sweep, a cluster failed, ...
    ValueError
        Bad arguments (the message names them).
    """
    t0 = time.perf_counter()
    settings = settings if settings is not None else SweepSettings()
    out, executor = _check_arguments(designs, out, chunk_size, jobs, scheduler, workers, client)
    h = sweep_hash(designs, settings)
    identity = {"sweep_hash": h, "n_designs": len(designs), "chunk_size": chunk_size}
    store = ChunkStore(out, identity)
    metadata = _metadata(designs, settings)
    if not restart and not parts_dir_for(out).exists() and store.finished_output():
        return SweepReport(
            out,
            len(designs),
            store.n_chunks,
            (),
            store.n_chunks,
            0,
            _count_errors(out),
            time.perf_counter() - t0,
            "none",
        )
    store.open(restart)
    try:
        done = store.done_chunks()
        todo = [k for k in range(store.n_chunks) if k not in done]
        computed, label, restarts = _compute_chunks(
            store, designs, settings, todo, len(done), executor, progress, key=f"tire2d-{h[:12]}"
        )
        store.assemble(metadata, keep_parts=keep_parts)
    finally:
        store.close()
    n_computed = sum(store.chunk_bounds(k)[1] - store.chunk_bounds(k)[0] for k in computed)
    return SweepReport(
        out,
        len(designs),
        store.n_chunks,
        tuple(computed),
        len(done),
        n_computed,
        _count_errors(out),
        time.perf_counter() - t0,
        label,
        restarts,
        n_warned=_count_warned(out),
    )


def _metadata(designs: DesignTable, settings: SweepSettings) -> dict[str, Any]:
    """What the output's metadata says about the sweep."""
    return {
        "settings": settings.to_dict(),
        "source": designs.source,
        "inputs": list(PARAM_NAMES),
        "outputs": output_names(settings),
        "units": {s.name: s.unit for s in parameter_specs()},
    }


def _compute_chunks(
    store: ChunkStore,
    designs: DesignTable,
    settings: SweepSettings,
    todo: list[int],
    n_done: int,
    executor: _Executor,
    progress: bool,
    key: str,
) -> tuple[list[int], str, int]:
    """Compute the chunks ``todo`` and write each to the store as it finishes.

    Returns the chunks computed (in the order they finished), the executor's label and the
    process-pool restarts.
    """
    schema = _schema(designs, settings)
    bar = _Progress(store.n_chunks, n_done, len(designs), progress)
    bar.start(sum(store.chunk_bounds(k)[1] - store.chunk_bounds(k)[0] for k in todo))
    computed: list[int] = []

    def block(k: int) -> np.ndarray:
        start, stop = store.chunk_bounds(k)
        return designs.values[start:stop]

    def on_result(k: int, outputs: dict[str, list]) -> None:
        start, stop = store.chunk_bounds(k)
        store.write_chunk(k, _chunk_table(designs, schema, start, stop, outputs))
        computed.append(k)
        bar.advance(stop - start)

    n_jobs = executor.jobs if executor.jobs is not None else _default_jobs()
    restarts = 0
    if executor.dask:
        with _dask_client(executor.client, executor.scheduler, executor.workers) as c:
            label = f"dask:{getattr(c.scheduler, 'address', '?')}"
            if todo:
                _run_dask(todo, block, settings, on_result, c, key=key)
    elif n_jobs == 1 or len(todo) <= 1:
        label = "serial"
        _run_serial(todo, block, settings, on_result)
    else:
        label = f"processes:{n_jobs}"
        restarts = _run_pool(todo, block, settings, on_result, n_jobs)
    bar.close()
    return computed, label, restarts


def _count_warned(out: Path) -> int:
    import pyarrow.compute as pc
    import pyarrow.parquet as pq

    t = pq.read_table(out, columns=["status", "assumption_warnings"])
    warned = pc.and_(
        pc.equal(t.column("status"), "ok"), pc.not_equal(t.column("assumption_warnings"), "")
    )
    return int(pc.sum(warned).as_py() or 0)


def _count_errors(out: Path) -> int:
    import pyarrow.compute as pc
    import pyarrow.parquet as pq

    status = pq.read_table(out, columns=["status"]).column("status")
    return int(pc.sum(pc.equal(status, "error")).as_py() or 0)
