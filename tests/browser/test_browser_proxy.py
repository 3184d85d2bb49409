"""Two tire2d servers behind nginx with deploy/nginx.conf (its upstream servers and port
replaced by local ones): pages open through the proxy, their websockets pass the upgrade and
the origin check (the servers allow the proxy's address only), each browser stays on one
server (the affinity cookie: no session is built twice), and the sessions answer. Skipped
without nginx (apt-get install nginx-light)."""

from __future__ import annotations

import re
import shutil
import subprocess
import time
import urllib.request
from pathlib import Path

import pytest

from app.units import number_text
from tire2d_core import preset
from tire2d_core.model.solver import solve

pytestmark = [pytest.mark.browser, pytest.mark.timeout(400)]

CONF = Path(__file__).resolve().parents[2] / "deploy" / "nginx.conf"
NGINX = shutil.which("nginx") or "/usr/sbin/nginx"


def proxy_conf(listen: int, backends: list[int], tmp: Path) -> Path:
    """deploy/nginx.conf with local backends and port, inside a main config of its own."""
    text = CONF.read_text()
    servers = "".join(f"    server 127.0.0.1:{p};\n" for p in backends)
    text, n = re.subn(r"(    server tire2d-\d:5006;\n)+", servers, text)
    assert n == 1
    text, n = re.subn(r"listen 8080;", f"listen 127.0.0.1:{listen};", text)
    assert n == 1
    site = tmp / "site.conf"
    site.write_text(text)
    main = tmp / "nginx.conf"
    main.write_text(
        f"pid {tmp}/nginx.pid;\nerror_log {tmp}/error.log;\nevents {{}}\nhttp {{\n"
        f"  access_log {tmp}/access.log;\n"
        + "".join(
            f"  {k}_temp_path {tmp}/{k};\n"
            for k in ("client_body", "proxy", "fastcgi", "uwsgi", "scgi")
        )
        + f"  include {site};\n}}\n"
    )
    return main


@pytest.mark.skipif(not Path(NGINX).exists(), reason="nginx is not installed")
def test_two_servers_behind_nginx(browser, tmp_path):
    from tests.support.browser import free_port, server_command, start_server, stop_server

    listen = free_port()
    origin = f"127.0.0.1:{listen}"
    logs, procs, ports = [], [], []
    nginx = None
    try:
        for k in range(2):
            port = free_port()
            log = tmp_path / f"server{k}.log"
            cmd = [*server_command(port), "--allow-websocket-origin", origin]
            procs.append(start_server(cmd, port, log_path=log))
            logs.append(log)
            ports.append(port)
        conf = proxy_conf(listen, ports, tmp_path)
        nginx = subprocess.Popen(
            [NGINX, "-c", str(conf), "-p", str(tmp_path), "-g", "daemon off;"],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.STDOUT,
        )
        deadline = time.monotonic() + 30
        while True:
            try:
                with urllib.request.urlopen(f"http://{origin}/liveness", timeout=5) as r:
                    assert r.status == 200
                    break
            except OSError:
                if time.monotonic() > deadline or nginx.poll() is not None:
                    raise
                time.sleep(0.2)
        pages = 4
        errors: list[str] = []
        for k in range(pages):
            context = browser.new_context()  # a new browser: no affinity cookie yet
            page = context.new_page()
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            ei = 5.0 + k
            page.goto(f"http://{origin}/?EI={ei:g}")
            want = number_text(solve(preset("thesis-2bar").replace(EI=ei), 10.0).load * 1e-3)
            card = page.locator(".results-card [data-q=load]")
            card.filter(has_text=want).wait_for(timeout=120_000)
            box = page.locator(".input-b input")
            box.fill("150")
            box.press("Enter")
            want = number_text(
                solve(preset("thesis-2bar").replace(EI=ei, b=0.15), 10.0).load * 1e-3
            )
            card.filter(has_text=want).wait_for(timeout=60_000)
            assert any(c["name"] == "tire2d_route" for c in context.cookies())
            context.close()
    finally:
        if nginx is not None:
            nginx.terminate()
            nginx.wait(timeout=30)
        for proc in procs:
            stop_server(proc)
    built = [len(re.findall(r"session built in", log.read_text())) for log in logs]
    print(f"{pages} pages through nginx; sessions built per server: {built}")
    assert sum(built) == pages  # each page's websocket reached the server of its GET
    assert errors == []
    for log in logs:
        assert "Traceback" not in log.read_text()
