"""The Dockerfile, checked without a Docker engine: its CMD is run exactly as written (with its
ENV), its HEALTHCHECK command is run against it, and the page it serves works in Chromium."""

from __future__ import annotations

import json
import os
import re
import shlex
import shutil
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from app.browser_support import free_port, start_server, stop_server, wait_for_dashboard

pytestmark = [pytest.mark.browser, pytest.mark.timeout(180)]

DOCKERFILE = Path(__file__).resolve().parents[2] / "Dockerfile"


def instructions() -> list[tuple[str, str]]:
    """(INSTRUCTION, arguments) of the Dockerfile, continuation lines joined."""
    text = re.sub(r"\\\n", " ", DOCKERFILE.read_text())
    out = []
    for line in text.splitlines():
        line = line.strip()
        if line and not line.startswith("#"):
            word, _, rest = line.partition(" ")
            out.append((word.upper(), rest.strip()))
    return out


def argv(form: str) -> list[str]:
    form = form.strip()
    return json.loads(form) if form.startswith("[") else ["/bin/sh", "-c", form]


def env_of() -> dict[str, str]:
    env: dict[str, str] = {}
    for word, rest in instructions():
        if word == "ENV":
            for item in shlex.split(rest):
                k, _, v = item.partition("=")
                env[k] = v
    return env


def last(word: str) -> str:
    found = [rest for w, rest in instructions() if w == word]
    assert found, f"Dockerfile has no {word}"
    return found[-1]


def test_dockerfile_shape():
    base = last("FROM")
    assert re.match(r"python:3\.\d+-slim", base), base
    assert last("USER") not in ("root", "0")
    assert "5006" in last("EXPOSE").split()
    assert "/liveness" in last("HEALTHCHECK")
    assert "TIRE2D_ALLOW_WEBSOCKET_ORIGIN" in env_of()
    assert any(w == "RUN" and "pip install ." in r for w, r in instructions())


def test_dockerfile_cmd_serves_the_dashboard(browser):
    cmd = argv(last("CMD"))
    assert cmd[:2] == ["tire2d", "serve"], cmd
    if shutil.which(cmd[0]) is None:
        pytest.fail(f"{cmd[0]!r} is not on PATH: install the package (pip install -e .)")
    port = int(cmd[cmd.index("--port") + 1])
    with socket.socket() as s:
        if s.connect_ex(("127.0.0.1", port)) == 0:
            pytest.skip(f"port {port} (the Dockerfile's) is in use on this machine")
    env = env_of()
    proc = start_server(cmd, port, env=env)  # exactly the CMD, with the image's ENV
    try:
        # the HEALTHCHECK command itself passes
        health = last("HEALTHCHECK")
        health_cmd = argv(health[health.index("CMD") + 3 :])
        r = subprocess.run(health_cmd, env={**os.environ, **env}, timeout=30, capture_output=True)
        assert r.returncode == 0, r.stderr.decode()
        # and the page works through the websocket origins the image allows
        ctx = browser.new_context(viewport={"width": 1420, "height": 1000})
        try:
            page = ctx.new_page()
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.goto(f"http://127.0.0.1:{port}/")
            wait_for_dashboard(page)
            page.locator(".results-card [data-q=load]").wait_for()
            assert errors == []
        finally:
            ctx.close()
    finally:
        stop_server(proc)


def test_panel_serve_script(browser):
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
        ctx = browser.new_context(viewport={"width": 1420, "height": 1000})
        try:
            page = ctx.new_page()
            errors: list[str] = []
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.goto(f"http://127.0.0.1:{port}/main?theta_L_deg=5")
            wait_for_dashboard(page)
            page.locator(".results-card [data-q=theta_L]").filter(has_text="5.00").wait_for()
            assert page.title().startswith("tire2d")
            assert errors == []
        finally:
            ctx.close()
    finally:
        stop_server(proc)
