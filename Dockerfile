# tire2d dashboard. Build: docker build -t tire2d .
# Run:   docker run -p 5006:5006 -e TIRE2D_ALLOW_WEBSOCKET_ORIGIN=localhost:5006 tire2d
# TIRE2D_ALLOW_WEBSOCKET_ORIGIN: comma-separated HOST[:PORT] list the browser may connect from
# (set it to the host name and port your users type in the address bar).
# TIRE2D_NUM_PROCS: server processes sharing the port (0: one per core); several containers
# behind a proxy with session affinity: docs/deploy.md.
FROM python:3.11-slim

ENV PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    TIRE2D_ALLOW_WEBSOCKET_ORIGIN=localhost:5006,127.0.0.1:5006 \
    TIRE2D_NUM_PROCS=1

WORKDIR /opt/tire2d
COPY pyproject.toml README.md ./
COPY tire2d_core ./tire2d_core
COPY app ./app
RUN pip install . \
    && useradd --create-home --uid 10001 --shell /usr/sbin/nologin tire2d

USER tire2d
WORKDIR /home/tire2d
EXPOSE 5006

HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["python", "-c", "import sys, urllib.request; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:5006/liveness', timeout=4).status == 200 else 1)"]

CMD ["tire2d", "serve", "--port", "5006", "--address", "0.0.0.0"]
