"""Helpers shared by the browser tests, the dashboard benchmarks and the screenshot script:
start ``tire2d serve`` as a subprocess on a free port, wait for /liveness, launch Debian's
Chromium through Playwright, and wait until the dashboard has rendered.

Test and benchmark support, not part of the product: the app never imports it, and the
container image leaves ``tests/`` out (.dockerignore).
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request
from collections.abc import Iterator, Sequence
from pathlib import Path

__all__ = [
    "CHROMIUM",
    "CHROMIUM_ARGS",
    "free_port",
    "server_command",
    "start_server",
    "stop_server",
    "running_server",
    "wait_for_http",
    "launch_chromium",
    "wait_for_dashboard",
    "rss_kib",
    "READY_JS",
]

CHROMIUM = os.environ.get("TIRE2D_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
    "--disable-dev-shm-usage",
]
REPO = Path(__file__).resolve().parents[2]

#: JS predicate: the Bokeh document is up and the deformed-shape source holds data
READY_JS = """() => {
  const B = window.Bokeh; if (!B || !B.documents || !B.documents.length) return false;
  const s = B.documents[0].get_model_by_name('shape_source');
  return !!(s && s.data && s.data.x && s.data.x.length > 0);
}"""


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def server_command(port: int) -> list[str]:
    """``tire2d serve`` on ``port`` (the console script if installed, else ``python -m``)."""
    exe = shutil.which("tire2d")
    base = [exe] if exe else [sys.executable, "-m", "tire2d_core"]
    return [*base, "serve", "--port", str(port), "--address", "127.0.0.1"]


def wait_for_http(url: str, timeout: float = 60.0, proc: subprocess.Popen | None = None) -> str:
    """GET ``url`` until it answers 200; return the body. Fails early if ``proc`` exits."""
    deadline = time.monotonic() + timeout
    last: Exception | None = None
    while time.monotonic() < deadline:
        if proc is not None and proc.poll() is not None:
            raise RuntimeError(f"server exited with code {proc.returncode} before {url} answered")
        try:
            with urllib.request.urlopen(url, timeout=5) as r:
                if r.status == 200:
                    return r.read().decode("utf-8", "replace")
        except Exception as e:  # connection refused while starting
            last = e
        time.sleep(0.1)
    raise TimeoutError(f"{url} did not answer within {timeout:.0f} s ({last})")


def start_server(
    cmd: Sequence[str],
    port: int,
    env: dict[str, str] | None = None,
    log_path: Path | None = None,
    timeout: float = 60.0,
) -> subprocess.Popen:
    """Start ``cmd`` (a server on ``port``) in its own process group; wait for /liveness.

    The server's prebuild pool is 2 sets unless ``TIRE2D_PREBUILD`` is given: pages come from
    prebuilt sets as in a class, without 30 background builds competing with every test (the
    pool's own tests set its size)."""
    full_env = {"TIRE2D_PREBUILD": "2", **os.environ, **(env or {})}
    out = open(log_path, "wb") if log_path else subprocess.DEVNULL  # noqa: SIM115
    proc = subprocess.Popen(
        list(cmd),
        cwd=REPO,
        env=full_env,
        stdout=out,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    try:
        wait_for_http(f"http://127.0.0.1:{port}/liveness", timeout=timeout, proc=proc)
    except Exception:
        stop_server(proc)
        raise
    return proc


def stop_server(proc: subprocess.Popen) -> None:
    """Stop a server started by :func:`start_server` (its process group only)."""
    if proc.poll() is None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGTERM)
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=10)


@contextlib.contextmanager
def running_server(
    port: int | None = None, log_path: Path | None = None
) -> Iterator[tuple[str, subprocess.Popen]]:
    """``with running_server() as (url, proc):`` — a dashboard for the duration."""
    port = port or free_port()
    proc = start_server(server_command(port), port, log_path=log_path)
    try:
        yield f"http://127.0.0.1:{port}", proc
    finally:
        stop_server(proc)


def launch_chromium(playwright, **kw):
    """Debian's Chromium, headless (Playwright cannot download its own browser here)."""
    return playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_ARGS, **kw)


def wait_for_dashboard(page, timeout_ms: float = 60_000) -> None:
    """Wait until the page's Bokeh document exists and the plots hold data."""
    page.wait_for_function(READY_JS, timeout=timeout_ms)


def rss_kib(pid: int) -> int:
    """Resident memory of a process [KiB] (Linux /proc)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1])
    return 0
