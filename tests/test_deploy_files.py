"""The deployment examples of docs/deploy.md agree with the server: port, environment
variables, session affinity, websocket upgrade. (They are not run here: no image can be
built on this machine; nginx.conf is run by tests/browser/test_browser_proxy.py.)"""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from app.serve.server import ORIGIN_ENV, PROCS_ENV

yaml = pytest.importorskip("yaml")
DEPLOY = Path(__file__).resolve().parents[1] / "deploy"
PORT = int(re.search(r"^EXPOSE (\d+)", (DEPLOY.parent / "Dockerfile").read_text(), re.M)[1])


def test_kubernetes_deployment_service_ingress():
    docs = {d["kind"]: d for d in yaml.safe_load_all((DEPLOY / "kubernetes.yaml").read_text())}
    assert set(docs) == {"Deployment", "Service", "Ingress"}
    (container,) = docs["Deployment"]["spec"]["template"]["spec"]["containers"]
    assert container["ports"][0]["containerPort"] == PORT
    assert {e["name"] for e in container["env"]} == {ORIGIN_ENV, PROCS_ENV}
    assert container["readinessProbe"]["httpGet"]["path"] == "/liveness"
    service = docs["Service"]["spec"]
    assert service["sessionAffinity"] == "ClientIP"
    assert service["selector"] == docs["Deployment"]["spec"]["selector"]["matchLabels"]
    notes = docs["Ingress"]["metadata"]["annotations"]
    assert notes["nginx.ingress.kubernetes.io/affinity"] == "cookie"
    assert int(notes["nginx.ingress.kubernetes.io/proxy-read-timeout"]) >= 3600


def test_compose_servers_behind_the_proxy():
    services = yaml.safe_load((DEPLOY / "compose.yaml").read_text())["services"]
    backends = [s for s in services if s.startswith("tire2d-")]
    assert len(backends) == 3
    for name in backends:
        assert services[name]["expose"] == [str(PORT)]
        assert set(services[name]["environment"]) == {ORIGIN_ENV, PROCS_ENV}
    assert "./nginx.conf:/etc/nginx/conf.d/default.conf:ro" in services["proxy"]["volumes"]
    conf = (DEPLOY / "nginx.conf").read_text()
    assert sorted(re.findall(r"server (tire2d-\d):(\d+);", conf)) == [
        (b, str(PORT)) for b in backends
    ]
    for needle in ("proxy_set_header Upgrade $http_upgrade", "proxy_http_version 1.1", "hash "):
        assert needle in conf
