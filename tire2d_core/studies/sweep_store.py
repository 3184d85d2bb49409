"""The parts directory of a sweep: finished chunks on disk, written exactly once in effect.

For an output ``FILE.parquet`` the parts live in ``FILE.parquet.parts/``:

* ``manifest.json`` — the sweep's identity (a SHA-256 over the designs and the settings),
  the number of designs and the chunk size. A rerun with the same identity resumes; a rerun
  of a different sweep into the same place is refused unless asked to restart.
* ``chunk-000123.parquet`` — the rows of chunk 123 (designs 123·size … 124·size − 1). Each is
  written to a temporary name and renamed into place (``os.replace``, atomic on POSIX), so a
  chunk file is either absent or complete; computing a chunk twice (a worker that died after
  finishing, a rerun) writes the same rows under the same name, so nothing is duplicated.
* ``lock`` — held (``flock``) while a process writes, so two runs cannot interleave.

:meth:`ChunkStore.assemble` streams the chunks in order into the output (again via a temporary
file and ``os.replace``), checking that chunk k holds exactly designs k·size … and that every
design appears once.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import uuid
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from ..errors import SweepError

__all__ = ["ChunkStore", "FORMAT", "METADATA_KEY", "parts_dir_for"]

#: Format tag of the manifest and of the output's metadata (2: rows carry the validity
#: columns and ``assumption_warnings``, issue 22; chunks of format 1 are not resumed).
FORMAT = "tire2d-sweep/2"
#: Key of the JSON metadata in the Parquet schema (chunks and final output).
METADATA_KEY = b"tire2d.sweep"
#: Rows per row group of the output (chunks are joined up to this; readers like large groups).
ROW_GROUP_ROWS = 65_536


def parts_dir_for(out: Path) -> Path:
    """``FILE.parquet`` → ``FILE.parquet.parts``."""
    return out.with_name(out.name + ".parts")


def _atomic_write_bytes(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def read_sweep_metadata(path: Path) -> dict[str, Any] | None:
    """The sweep metadata of a Parquet file written by a sweep, None if it has none."""
    meta = pq.read_schema(path).metadata or {}
    raw = meta.get(METADATA_KEY)
    return json.loads(raw) if raw else None


class ChunkStore:
    """Finished chunks of one sweep (see the module docstring).

    Parameters
    ----------
    out : Path
        The final output file.
    identity : dict
        Must hold ``sweep_hash``, ``n_designs`` and ``chunk_size``; stored as the manifest and
        in every chunk's metadata.
    """

    def __init__(self, out: Path, identity: dict[str, Any]) -> None:
        self.out = Path(out)
        self.dir = parts_dir_for(self.out)
        self.identity = dict(identity, format=FORMAT)
        self.n_designs = int(identity["n_designs"])
        self.chunk_size = int(identity["chunk_size"])
        self.n_chunks = -(-self.n_designs // self.chunk_size)
        self._lock_file = None

    # ------------------------------------------------------------------ life cycle
    def open(self, restart: bool) -> None:
        """Create or resume the parts directory; take the lock. Raises :class:`SweepError`
        if it holds another sweep (or the output is another sweep's) and not ``restart``."""
        if restart:
            self._discard()
        else:
            self._check_existing_output()
        self.dir.mkdir(parents=True, exist_ok=True)
        self._lock()
        manifest = self.dir / "manifest.json"
        if manifest.exists():
            try:
                old = json.loads(manifest.read_text())
            except (OSError, ValueError):
                old = {}
            self._check_same(old, where=str(self.dir))
        elif any(self.dir.glob("chunk-*.parquet")):
            raise SweepError(
                f"{self.dir} holds chunks but no manifest; rerun with --restart "
                "(restart=True) to discard them"
            )
        else:
            _atomic_write_bytes(manifest, json.dumps(self.identity, indent=1).encode())
        for tmp in self.dir.glob(".*.tmp-*"):  # left by a run that was killed
            with contextlib.suppress(OSError):
                tmp.unlink()

    def close(self) -> None:
        """Release the lock."""
        if self._lock_file is not None:
            self._lock_file.close()
            self._lock_file = None

    def _lock(self) -> None:
        try:
            import fcntl
        except ImportError:  # not POSIX: no protection against two concurrent runs
            return
        f = open(self.dir / "lock", "a+")  # noqa: SIM115 (held until close())
        try:
            fcntl.flock(f.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            f.close()
            raise SweepError(
                f"another process is running this sweep into {self.out} "
                f"(lock {self.dir / 'lock'} is held)"
            ) from None
        self._lock_file = f

    def _discard(self) -> None:
        if self.dir.exists():
            shutil.rmtree(self.dir)
        if self.out.exists():
            self.out.unlink()

    def _check_same(self, old: dict[str, Any], where: str, chunks: bool = True) -> None:
        if (
            old.get("sweep_hash") != self.identity["sweep_hash"]
            or old.get("n_designs") != self.n_designs
        ):
            raise SweepError(
                f"{where} holds results of a different sweep (other designs or "
                "settings); rerun with --restart (restart=True) to discard them, "
                "or write to another --out"
            )
        if chunks and old.get("chunk_size") != self.chunk_size:
            raise SweepError(
                f"{where} was started with --chunk-size {old.get('chunk_size')}; "
                f"resume with that chunk size or rerun with --restart"
            )

    def _check_existing_output(self) -> None:
        if not self.out.exists() or self.dir.exists():
            return
        try:
            meta = read_sweep_metadata(self.out)
        except (OSError, pa.ArrowException):
            meta = None
        if meta is None:
            raise SweepError(
                f"{self.out} exists and is not a tire2d sweep output; remove it, "
                "rerun with --restart, or write to another --out"
            )
        self._check_same(meta, where=str(self.out), chunks=False)

    def finished_output(self) -> bool:
        """Whether the output already holds this sweep complete (nothing to compute)."""
        if not self.out.exists():
            return False
        try:
            meta = read_sweep_metadata(self.out)
        except (OSError, pa.ArrowException, ValueError):
            return False
        return (
            bool(meta)
            and meta.get("sweep_hash") == self.identity["sweep_hash"]
            and pq.read_metadata(self.out).num_rows == self.n_designs
        )

    # ------------------------------------------------------------------ chunks
    def chunk_path(self, k: int) -> Path:
        return self.dir / f"chunk-{k:06d}.parquet"

    def chunk_bounds(self, k: int) -> tuple[int, int]:
        """Designs [start, stop) of chunk k."""
        start = k * self.chunk_size
        return start, min(start + self.chunk_size, self.n_designs)

    def _metadata(self) -> dict[bytes, bytes]:
        return {METADATA_KEY: json.dumps(self.identity).encode()}

    def write_chunk(self, k: int, table: pa.Table) -> None:
        """Write chunk k atomically (same name, same rows, however often it is written)."""
        start, stop = self.chunk_bounds(k)
        design = table.column("design").to_pylist()
        if design != list(range(start, stop)):
            raise SweepError(
                f"chunk {k} should hold designs {start}…{stop - 1}, got {len(design)} rows"
            )
        table = table.replace_schema_metadata(self._metadata())
        path = self.chunk_path(k)
        tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}")
        pq.write_table(table, tmp)
        with open(tmp, "rb") as f:
            os.fsync(f.fileno())
        os.replace(tmp, path)

    def _chunk_ok(self, k: int) -> bool:
        path = self.chunk_path(k)
        try:
            meta = pq.read_metadata(path)
        except (OSError, pa.ArrowException):
            return False
        start, stop = self.chunk_bounds(k)
        kv = meta.metadata or {}
        raw = kv.get(METADATA_KEY)
        return (
            meta.num_rows == stop - start
            and raw is not None
            and json.loads(raw).get("sweep_hash") == self.identity["sweep_hash"]
        )

    def done_chunks(self) -> set[int]:
        """Chunks already on disk and valid (a damaged or foreign file is removed)."""
        done = set()
        for path in self.dir.glob("chunk-*.parquet"):
            try:
                k = int(path.stem.split("-")[1])
            except (IndexError, ValueError):
                continue
            if 0 <= k < self.n_chunks and self._chunk_ok(k):
                done.add(k)
            else:
                path.unlink()
        return done

    # ------------------------------------------------------------------ output
    def _tables(self) -> Iterator[pa.Table]:
        for k in range(self.n_chunks):
            path = self.chunk_path(k)
            if not path.exists():
                raise SweepError(f"chunk {k} is missing from {self.dir}; rerun to compute it")
            table = pq.read_table(path)
            start, stop = self.chunk_bounds(k)
            design = table.column("design")
            if design.to_pylist() != list(range(start, stop)):
                raise SweepError(
                    f"{path} does not hold exactly designs {start}…{stop - 1}; delete it and rerun"
                )
            yield table

    def assemble(self, metadata: dict[str, Any], keep_parts: bool = False) -> int:
        """Write the output from the chunks, in design order; return the number of rows.

        ``metadata`` (JSON-ready) is stored in the output's schema under
        :data:`METADATA_KEY`, with this sweep's identity.
        """
        tmp = self.out.with_name(f".{self.out.name}.tmp-{os.getpid()}-{uuid.uuid4().hex[:8]}")
        meta = {METADATA_KEY: json.dumps({**metadata, **self.identity}).encode()}
        rows = 0
        writer = None
        batch: list[pa.Table] = []

        def flush() -> None:
            if batch:
                writer.write_table(pa.concat_tables(batch))
                batch.clear()

        try:
            for table in self._tables():
                table = table.replace_schema_metadata(meta)
                if writer is None:
                    writer = pq.ParquetWriter(tmp, table.schema)
                batch.append(table)
                rows += table.num_rows
                if sum(t.num_rows for t in batch) >= ROW_GROUP_ROWS:
                    flush()
            if writer is not None:
                flush()
                writer.close()
                writer = None
            if rows != self.n_designs:
                raise SweepError(f"assembled {rows} rows for {self.n_designs} designs")
            with open(tmp, "rb") as f:
                os.fsync(f.fileno())
            os.replace(tmp, self.out)
        finally:
            if writer is not None:
                writer.close()
            if tmp.exists():
                tmp.unlink()
        if not keep_parts:
            self.close()
            shutil.rmtree(self.dir)
        return rows
