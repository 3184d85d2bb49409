"""The container: the image built from the Dockerfile as it is, with podman, and run as in
production (read-only root file system, host network), checked from outside: /liveness, the
page and a slider change in Chromium, the user, the HEALTHCHECK, the websocket origins, a clean
stop on SIGTERM as PID 1 and under an init. Also, without an engine: SIGTERM stops ``tire2d
serve`` cleanly as an ordinary process, ``panel serve app/main.py`` works, the lock file covers
pyproject.toml, and a failing build is reported in one line with the end of its log.

The image is built once per session (fixture ``image``, ~1 min cached, ~4 min fresh); podman,
runc and the base image come from ``bash scripts/container-base`` (scripts/test runs it and sets
TIRE2D_REQUIRE_CONTAINER=1, so that there a missing engine fails instead of skipping).
Run only these: ``python -m pytest -m container``; skip them: ``-m "not container"``.
"""

from __future__ import annotations

import http.server
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time
from dataclasses import dataclass
from pathlib import Path
from types import SimpleNamespace

import pytest
from packaging.requirements import Requirement

from app.page.controls import round_sig
from app.serve.memory import JEMALLOC_CONF
from app.units import number_text
from tests.support.browser import (
    READY_JS,
    REPO,
    free_port,
    server_command,
    start_server,
    stop_server,
    wait_for_dashboard,
    wait_for_http,
)
from tire2d_core import preset
from tire2d_core.model.solver import solve

pytestmark = pytest.mark.timeout(180)

PODMAN = ["podman", "--runtime", "runc"]  # crun refuses these machines' hybrid cgroups
BASE = "docker.io/library/python:3.11-slim"
TAG = "localhost/tire2d:test"
#: the build command of README (Container), on the repository as the context
BUILD = [
    *PODMAN,
    "build",
    "--pull=never",
    "--format",
    "docker",
    "--network",
    "host",
    "-v",
    "/etc/ssl/certs/ca-certificates.crt:/etc/ssl/certs/ca-certificates.crt:ro",
]
MAX_ADDED_MIB = 450  # what the image may add to its base [MiB]
LOCK = REPO / "requirements-image.txt"
STOP_S = 10.0  # docker/podman stop's default grace period [s]
MiB = 2**20


# --- building ----------------------------------------------------------------------------------
class BuildError(Exception):
    """A failed image build: ``str()`` is one line; ``tail`` the end of the build log."""

    def __init__(self, reason: str, tail: str):
        super().__init__(reason)
        self.tail = tail


def build_image(context: Path, tag: str, log_path: Path, timeout: float = 1500.0) -> float:
    """``podman build`` ``context`` as ``tag``, the log in ``log_path``; the build time [s].
    Raises :class:`BuildError` naming the failing step (podman's ``Error:`` line)."""
    t0 = time.monotonic()
    with open(log_path, "wb") as log:
        try:
            rc = subprocess.run(
                [*BUILD, "-t", tag, str(context)],
                stdout=log,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
                timeout=timeout,
            ).returncode
        except subprocess.TimeoutExpired:
            rc = None
    lines = log_path.read_text(errors="replace").splitlines()
    tail = "\n".join(lines[-25:])
    if rc is None:
        raise BuildError(f"image build did not finish within {timeout:.0f} s", tail)
    if rc != 0:
        errors = [line.strip() for line in lines if line.startswith("Error:")]
        reason = errors[-1] if errors else f"podman build exited with code {rc}"
        raise BuildError(f"image build failed: {reason}", tail)
    return time.monotonic() - t0


def podman(*args: str, timeout: float = 120.0, check: bool = True) -> str:
    r = subprocess.run(
        [*PODMAN, *args], capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL
    )
    if check and r.returncode != 0:
        raise AssertionError(f"podman {' '.join(args)}: exit {r.returncode}: {r.stderr.strip()}")
    return r.stdout.strip()


def image_size(ref: str) -> int:
    return int(podman("image", "inspect", "--format", "{{.Size}}", ref))


def _unavailable(why: str) -> None:
    if os.environ.get("TIRE2D_REQUIRE_CONTAINER") == "1":
        pytest.fail(f"{why} (TIRE2D_REQUIRE_CONTAINER=1)")
    pytest.skip(why)


@dataclass
class Image:
    tag: str
    build_s: float
    size: int
    base_size: int
    cmd: list[str]


@pytest.fixture(scope="session")
def image(tmp_path_factory, pytestconfig) -> Image:
    """The image built from the repository's Dockerfile, once per session."""
    if shutil.which("podman") is None:
        _unavailable("podman is not installed: bash scripts/container-base")
    if subprocess.run([*PODMAN, "image", "exists", BASE]).returncode != 0:
        _unavailable(f"no base image {BASE}: bash scripts/container-base")
    log = tmp_path_factory.mktemp("image") / "build.log"
    try:
        build_s = build_image(REPO, TAG, log)
    except BuildError as e:
        pytest.fail(f"{e}\n--- last lines of {log} ---\n{e.tail}", pytrace=False)
    size, base_size = image_size(TAG), image_size(BASE)
    cmd = json.loads(podman("image", "inspect", "--format", "{{json .Config.Cmd}}", TAG))
    line = (
        f"container image {TAG}: {size / MiB:.0f} MiB, {(size - base_size) / MiB:.0f} MiB over "
        f"its base ({base_size / MiB:.0f} MiB); built in {build_s:.0f} s"
    )
    capture = pytestconfig.pluginmanager.get_plugin("capturemanager")
    reporter = pytestconfig.pluginmanager.get_plugin("terminalreporter")
    if capture is not None and reporter is not None:
        with capture.global_and_fixture_disabled():
            reporter.write_line("\n" + line)
    else:
        print(line)
    return Image(TAG, build_s, size, base_size, cmd)


# --- running -----------------------------------------------------------------------------------
class Container:
    """A container of the image, run in the background (``podman run -d``)."""

    _count = 0

    def __init__(self, image: Image, port: int, env: dict[str, str], init: bool = False):
        Container._count += 1
        self.name = f"tire2d-test-{os.getpid()}-{Container._count}"
        self.port = port
        cmd = list(image.cmd)
        cmd[cmd.index("--port") + 1] = str(port)  # the image's CMD, on this port
        podman(
            "run",
            "--detach",
            "--name",
            self.name,
            "--network",
            "host",
            "--read-only",  # the whole root file system; the server writes nowhere but /tmp
            "--read-only-tmpfs=false",
            "--tmpfs",
            "/tmp",
            "--health-interval",
            "disable",  # no systemd timer here; `podman healthcheck run` runs it
            *(["--init"] if init else []),
            *[f"--env={k}={v}" for k, v in env.items()],
            image.tag,
            *(cmd if cmd != image.cmd else []),
        )
        try:
            self.wait_until_live()
        except Exception:
            self.remove()
            raise

    @property
    def url(self) -> str:
        return f"http://127.0.0.1:{self.port}"

    def running(self) -> bool:
        return podman("inspect", "--format", "{{.State.Running}}", self.name) == "true"

    def wait_until_live(self, timeout: float = 120.0) -> None:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if not self.running():
                raise AssertionError(f"container exited before answering:\n{self.logs()}")
            try:
                wait_for_http(self.url + "/liveness", timeout=2)
                return
            except TimeoutError:
                pass
        raise TimeoutError(f"{self.url}/liveness did not answer in {timeout:.0f} s:\n{self.logs()}")

    def logs(self) -> str:
        r = subprocess.run([*PODMAN, "logs", self.name], capture_output=True, text=True)
        return r.stdout + r.stderr

    def exec(self, *args: str) -> subprocess.CompletedProcess:
        return subprocess.run(
            [*PODMAN, "exec", self.name, *args], capture_output=True, text=True, timeout=60
        )

    def stop(self) -> tuple[float, int]:
        """``podman stop`` (SIGTERM, then SIGKILL after 10 s): (seconds, exit code)."""
        t0 = time.monotonic()
        podman("stop", "--time", f"{STOP_S:.0f}", self.name, timeout=60)
        elapsed = time.monotonic() - t0
        return elapsed, int(podman("inspect", "--format", "{{.State.ExitCode}}", self.name))

    def remove(self) -> None:
        subprocess.run([*PODMAN, "rm", "--force", "--time", "0", self.name], capture_output=True)


class EmbeddingSite:
    """Another site on this machine, http://127.0.0.1:PORT/, whose page embeds the dashboard at
    ``dashboard_url`` with Bokeh's ``server_document``: its websocket is cross-origin, the case
    TIRE2D_ALLOW_WEBSOCKET_ORIGIN is for (the dashboard's own pages are same-origin and always
    connect)."""

    def __init__(self, dashboard_url: str):
        from bokeh.embed import server_document

        body = (
            "<!doctype html><html><head><title>embedding site</title></head><body>"
            f"{server_document(dashboard_url)}</body></html>"
        ).encode()

        class Page(http.server.BaseHTTPRequestHandler):
            def do_GET(self):
                self.send_response(200)
                self.send_header("Content-Type", "text/html; charset=utf-8")
                self.send_header("Content-Length", str(len(body)))
                self.end_headers()
                self.wfile.write(body)

            def log_message(self, *args):
                pass

        self.port = free_port()
        self._server = http.server.ThreadingHTTPServer(("127.0.0.1", self.port), Page)
        threading.Thread(target=self._server.serve_forever, daemon=True).start()

    def close(self) -> None:
        self._server.shutdown()
        self._server.server_close()


@pytest.fixture(scope="session")
def served(image):
    """``(container, site)``: the image's CMD as it is (port 5006, which its HEALTHCHECK asks)
    with TIRE2D_ALLOW_WEBSOCKET_ORIGIN=localhost:SITE_PORT, the origin of ``site``'s page when
    it is opened as http://localhost:SITE_PORT/ (as http://127.0.0.1:SITE_PORT/ it is foreign)."""
    port = int(image.cmd[image.cmd.index("--port") + 1])
    with socket.socket() as s:
        if s.connect_ex(("127.0.0.1", port)) == 0:
            _unavailable(f"port {port} (the image's) is in use on this machine")
    site = EmbeddingSite(f"http://127.0.0.1:{port}/")
    try:
        c = Container(image, port, {"TIRE2D_ALLOW_WEBSOCKET_ORIGIN": f"localhost:{site.port}"})
        try:
            yield c, site
        finally:
            c.remove()
    finally:
        site.close()


@pytest.fixture
def page(browser):
    """A fresh page in Chromium, with what it logged: ``.page``, ``.console`` (every console
    message), ``.errors`` (console errors, page errors), ``.failed`` (requests failed or >= 400)."""
    ctx = browser.new_context(viewport={"width": 1420, "height": 1000})
    p = ctx.new_page()
    p.set_default_timeout(60_000)
    w = SimpleNamespace(page=p, console=[], errors=[], failed=[])

    def on_console(m):
        w.console.append(m.text)
        if m.type == "error":
            w.errors.append(m.text)

    p.on("console", on_console)
    p.on("pageerror", lambda e: w.errors.append(f"pageerror: {e}"))
    p.on("response", lambda r: w.failed.append(f"{r.status} {r.url}") if r.status >= 400 else None)
    p.on("requestfailed", lambda r: w.failed.append(f"failed {r.url}"))
    try:
        yield w
    finally:
        ctx.close()


def wait_console(w, text: str, timeout: float = 30.0) -> str:
    """The first console message containing ``text`` (case-insensitive), waiting for it."""
    deadline = time.monotonic() + timeout
    while True:
        found = [m for m in w.console if text.lower() in m.lower()]
        if found:
            return found[0]
        if time.monotonic() > deadline:
            raise TimeoutError(f"no console message with {text!r} in {timeout:.0f} s: {w.console}")
        w.page.wait_for_timeout(100)  # lets Playwright deliver the page's events


def card(page, key: str) -> str:
    return page.locator(f".results-card [data-q={key}]").inner_text().strip()


def source_length(page, name: str, column: str) -> int:
    return page.evaluate(
        "([n, c]) => (Bokeh.documents[0].get_model_by_name(n).data[c] || []).length",
        [name, column],
    )


def widget_value(page, css_class: str, prop: str = "value"):
    return page.evaluate(
        """([cls, prop]) => {
            const doc = Bokeh.documents[0];
            const models = doc.all_models ? [...doc.all_models] : [...doc._all_models.values()];
            const m = models.find(m => m.css_classes && m.css_classes.includes(cls));
            return m ? m[prop] : null;
        }""",
        [css_class, prop],
    )


# --- the container -----------------------------------------------------------------------------
@pytest.mark.container
@pytest.mark.timeout(1500)
def test_image_builds_within_its_size_budget(image):
    assert image.cmd[:2] == ["tire2d", "serve"], image.cmd
    added = (image.size - image.base_size) / MiB
    assert added <= MAX_ADDED_MIB, f"the image adds {added:.0f} MiB to its base"
    # multi-stage: the runtime image has the virtual environment but no pip, caches or sources
    layers = podman("history", "--format", "{{.CreatedBy}}", image.tag)
    assert "COPY" in layers
    assert "pip install" not in layers


@pytest.mark.container
@pytest.mark.timeout(1500)
def test_liveness_user_healthcheck_read_only(served):
    served, _ = served
    assert json.loads(wait_for_http(served.url + "/liveness")) == {"/liveness": True}
    status = served.exec("cat", "/proc/1/status").stdout
    uids = re.search(r"^Uid:\s+(.*)$", status, re.M).group(1).split()
    assert set(uids) == {"10001"}, status  # the server (PID 1) runs as the image's user
    assert "tire2d" in served.exec("cat", "/proc/1/cmdline").stdout
    # the image's allocator (Dockerfile: libjemalloc2, preloaded with memory.JEMALLOC_CONF)
    assert "libjemalloc" in served.exec("cat", "/proc/1/maps").stdout
    assert f"MALLOC_CONF={JEMALLOC_CONF}" in served.exec("cat", "/proc/1/environ").stdout
    r = subprocess.run([*PODMAN, "healthcheck", "run", served.name], capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    # the root file system is read-only; /tmp (tmpfs) is the only place it could write
    r = served.exec("touch", "/opt/venv/probe")
    assert r.returncode != 0 and "Read-only file system" in r.stderr, r
    assert served.exec("touch", "/tmp/probe").returncode == 0
    assert served.exec("touch", "/home/tire2d/probe").returncode != 0


@pytest.mark.container
@pytest.mark.browser
@pytest.mark.timeout(1500)
def test_page_renders_and_a_slider_change_updates_the_numbers(served, page, tmp_path):
    container, _ = served
    p = page.page
    p.goto(container.url + "/")
    wait_for_dashboard(p)
    p.locator(".results-card [data-q=load]").wait_for()
    assert p.title().startswith("tire2d")
    assert card(p, "load") == number_text(solve(preset("thesis-2bar"), 10.0).load * 1e-3)
    for name, column in (
        ("shape_source", "x"),
        ("pressure_source", "p"),
        ("curve_source", "F"),
        ("band_contact", "x0"),
    ):
        assert source_length(p, name, column) > 0, name
    # a slider change: the numbers become the core's for the new value
    load0 = card(p, "load")
    handle = p.locator(".slider-EI .noUi-handle")
    handle.focus()
    for _ in range(5):
        handle.press("ArrowRight")
    p.locator(".results-card [data-q=load]").filter(has_not_text=load0).wait_for()
    ei = round_sig(10 ** widget_value(p, "slider-EI", "value_throttled"), 3)
    assert ei > preset("thesis-2bar").EI
    expected = number_text(solve(preset("thesis-2bar").replace(EI=ei), 10.0).load * 1e-3)
    p.locator(".results-card [data-q=load]").filter(has_text=expected).wait_for()
    p.screenshot(path=tmp_path / "container.png", full_page=True)
    # every tab renders from what the image ships (nothing pruned that a tab needs)
    for tab, ready in (
        ("Sensitivity", ".sensitivity-tab"),
        ("Fit to data", ".fit-tab"),
        ("Design space", ".ds-upload"),
    ):
        p.get_by_text(tab, exact=True).click()
        p.locator(ready).first.wait_for(state="attached")
    p.wait_for_load_state("networkidle")
    assert page.errors == [] and page.failed == [], (page.errors, page.failed)


@pytest.mark.container
@pytest.mark.browser
@pytest.mark.timeout(1500)
def test_the_allowed_websocket_origin_connects_and_a_foreign_one_is_refused(served, page):
    container, site = served
    # the origin of TIRE2D_ALLOW_WEBSOCKET_ORIGIN: the embedded dashboard works
    page.page.goto(f"http://localhost:{site.port}/")
    wait_for_dashboard(page.page)
    page.page.locator(".results-card [data-q=load]").wait_for()
    assert page.errors == []
    # the same page from a foreign origin: the script is served, the websocket refused (403)
    page.page.goto(f"http://127.0.0.1:{site.port}/")
    assert "Could not open websocket" in wait_console(page, "Failed to connect", timeout=60)
    assert any("Unexpected response code: 403" in e for e in page.errors), page.errors
    assert not page.page.evaluate(READY_JS)
    log = container.logs()
    refusal = f"Refusing websocket connection from Origin 'http://127.0.0.1:{site.port}'"
    assert refusal in log, log[-3000:]
    assert f"currently we allow origins {{'localhost:{site.port}'}}" in log, log[-3000:]


@pytest.mark.container
@pytest.mark.browser
@pytest.mark.timeout(1500)
@pytest.mark.parametrize("init", [False, True], ids=["server-is-pid-1", "under-init"])
def test_sigterm_closes_the_sessions_and_exits_0(image, page, init):
    port = free_port()
    c = Container(image, port, {"TIRE2D_ALLOW_WEBSOCKET_ORIGIN": f"127.0.0.1:{port}"}, init)
    try:
        pid1 = c.exec("cat", "/proc/1/cmdline").stdout.split("\0")
        # PID 1 is the server (python running the tire2d script) or podman's init
        assert pid1[0] == "/run/podman-init" if init else pid1[1].endswith("/tire2d"), pid1
        page.page.goto(c.url + "/")
        wait_for_dashboard(page.page)
        elapsed, code = c.stop()
        assert code == 0, c.logs()
        assert elapsed < STOP_S, f"podman stop took {elapsed:.1f} s"
        assert "closed 1 session(s); stopped" in c.logs()
        assert "1001 (server shutting down)" in wait_console(page, "Lost websocket")
    finally:
        c.remove()


@pytest.mark.container
@pytest.mark.timeout(600)
def test_a_failing_build_says_why_in_one_line(tmp_path):
    if (
        shutil.which("podman") is None
        or subprocess.run([*PODMAN, "image", "exists", BASE]).returncode
    ):
        _unavailable("podman and its base image are needed: bash scripts/container-base")
    (tmp_path / "Dockerfile").write_text(
        f"FROM {BASE}\nRUN echo 'no such package: tire2d-missing' && exit 3\n"
    )
    with pytest.raises(BuildError) as e:
        build_image(tmp_path, "localhost/tire2d-broken:test", tmp_path / "build.log")
    reason = str(e.value)
    assert "\n" not in reason and reason.startswith("image build failed: Error:"), reason
    assert "exit status 3" in reason, reason
    assert "no such package: tire2d-missing" in e.value.tail


# --- without an engine -------------------------------------------------------------------------
def test_lock_file_pins_every_dependency_with_hashes():
    """requirements-image.txt (pip-compile, README) covers pyproject.toml's dependencies and
    build system: a dependency added without refreshing the lock fails here."""
    tomllib = pytest.importorskip("tomllib")
    text = re.sub(r"\\\n", " ", LOCK.read_text())
    pins: dict[str, tuple[str, str]] = {}
    for line in text.splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            spec, _, hashes = line.partition(" ")
            req = Requirement(spec)
            assert "--hash=sha256:" in hashes, line
            (pinned,) = req.specifier
            assert pinned.operator == "==", line
            pins[req.name.lower().replace("_", "-")] = pinned.version
    project = tomllib.loads((REPO / "pyproject.toml").read_text())
    wanted = project["project"]["dependencies"] + project["build-system"]["requires"]
    for dep in map(Requirement, wanted):
        name = dep.name.lower().replace("_", "-")
        assert name in pins, f"{name} is not in {LOCK.name}: refresh it (README, Container)"
        assert dep.specifier.contains(pins[name]), f"{name}=={pins[name]} vs {dep}"


@pytest.mark.browser
def test_sigterm_stops_tire2d_serve_cleanly(browser, page, tmp_path):
    """As an ordinary process (not PID 1): SIGTERM closes the open session and exits 0."""
    port = free_port()
    log = tmp_path / "server.log"
    proc = start_server(server_command(port), port, log_path=log)
    try:
        page.page.goto(f"http://127.0.0.1:{port}/")
        wait_for_dashboard(page.page)
        t0 = time.monotonic()
        proc.send_signal(signal.SIGTERM)
        code = proc.wait(timeout=STOP_S)
        elapsed = time.monotonic() - t0
        text = log.read_text()
        assert code == 0, text
        assert elapsed < STOP_S
        assert "closed 1 session(s); stopped" in text, text
        assert "code=1001, reason='server shutting down'" in text, text
        assert "1001 (server shutting down)" in wait_console(page, "Lost websocket")
    finally:
        stop_server(proc)


@pytest.mark.browser
def test_panel_serve_script(browser, page):
    """``panel serve app/main.py`` works as well as ``tire2d serve``."""
    port = free_port()
    cmd = [
        sys.executable,
        "-m",
        "panel",
        "serve",
        "app/main.py",
        "--port",
        str(port),
        "--address",
        "127.0.0.1",
        "--liveness",
        "--allow-websocket-origin",
        f"127.0.0.1:{port}",
    ]
    proc = start_server(cmd, port)
    try:
        page.page.goto(f"http://127.0.0.1:{port}/main?theta_L_deg=5")
        wait_for_dashboard(page.page)
        page.page.locator(".results-card [data-q=theta_L]").filter(has_text="5.00").wait_for()
        assert page.page.title().startswith("tire2d")
        assert page.errors == []
    finally:
        stop_server(proc)
