# tire2d dashboard. Build: docker build -t tire2d .
# Run:   docker run -p 5006:5006 --read-only --tmpfs /tmp tire2d
# TIRE2D_ALLOW_WEBSOCKET_ORIGIN: comma-separated HOST[:PORT] of the other sites whose pages may
# open the dashboard's websocket (pages that embed it; the public name behind a proxy that
# rewrites Host); the dashboard's own pages always connect (README, Container).
# The Python packages are those of requirements-image.txt (hash-locked; README: how to refresh).
# Without a registry: bash scripts/container-base makes the base image (README, Container).
# TIRE2D_NUM_PROCS: server processes sharing the port (0: one per core); several containers
# behind a proxy with session affinity: docs/deploy.md.
# TIRE2D_PREBUILD: pages' figures and controls each process builds ahead while idle, for a
# class opening at once (0: none; about 3 MiB each, docs/deploy.md).

# --- locked: a virtual environment in /opt/venv with exactly the locked packages -----------
FROM docker.io/library/python:3.11-slim AS locked

# PIP_CERT: the system's CA bundle (build with it mounted from the host where a proxy needs it)
ENV PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    PIP_CERT=/etc/ssl/certs/ca-certificates.crt \
    PYTHONDONTWRITEBYTECODE=1

COPY requirements-image.txt /tmp/
RUN python3 -m venv /opt/venv \
    && /opt/venv/bin/pip install --no-deps --require-hashes --only-binary=:all: \
       -r /tmp/requirements-image.txt

# --- app: tire2d alone in /opt/tire2d, built offline by the locked setuptools -------------
# (its own layer in the image: a change of the code leaves the packages' layer as it was)
FROM locked AS app
WORKDIR /src
COPY pyproject.toml README.md ./
COPY tire2d_core ./tire2d_core
COPY app ./app
RUN /opt/venv/bin/pip install --no-deps --no-build-isolation --no-index --target /opt/tire2d .

# --- deps: the environment without what the server never reads ----------------------------
# pip and setuptools; test suites; C, C++, Cython and TypeScript sources and headers; source
# maps of the JavaScript bundles; pyarrow's Flight and S3 libraries; Panel's bundles for panes
# the dashboard does not use (README, Container: what takes the space)
FROM locked AS deps
RUN /opt/venv/bin/python -m pip uninstall --yes --quiet setuptools pip \
    && cd /opt/venv/lib/python3*/site-packages \
    && find . -depth -type d -name tests -exec rm -rf {} + \
    && find . -type f \( -name '*.pyx' -o -name '*.pxd' -o -name '*.pxi' -o -name '*.h' \
       -o -name '*.hpp' -o -name '*.c' -o -name '*.cc' -o -name '*.cpp' -o -name '*.ts' \
       -o -name '*.map' \) -delete \
    && rm -rf pyarrow/include pyarrow/src \
       pyarrow/libarrow_flight.so* pyarrow/_flight.*.so pyarrow/libarrow_s3.so* pyarrow/_s3fs.*.so \
       panel/dist/bundled/deckglplot panel/dist/bundled/aceplot \
       panel/dist/bundled/abstractvtkplot panel/dist/bundled/perspective \
       panel/dist/bundled/plotlyplot

# --- runtime: the base image, the packages, tire2d and an unprivileged user ---------------
FROM docker.io/library/python:3.11-slim

ENV PATH=/opt/tire2d/bin:/opt/venv/bin:$PATH \
    PYTHONPATH=/opt/tire2d \
    PYTHONDONTWRITEBYTECODE=1 \
    PYTHONUNBUFFERED=1 \
    OPENBLAS_NUM_THREADS=1 \
    PYTHONMALLOC=malloc \
    TIRE2D_ALLOW_WEBSOCKET_ORIGIN=localhost:5006,127.0.0.1:5006 \
    TIRE2D_NUM_PROCS=1 \
    TIRE2D_PREBUILD=30

# jemalloc, preloaded: it returns a class's freed memory where glibc's heap keeps the pages
# (about 17 % less resident memory after a class: app/serve/memory.py, docs/deploy.md)
RUN apt-get update -qq \
    && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
       libjemalloc2 >/dev/null \
    && rm -rf /var/lib/apt/lists/* /var/cache/apt/*.bin /var/cache/apt/archives/*.deb \
    && useradd --create-home --uid 10001 --shell /usr/sbin/nologin tire2d
ENV LD_PRELOAD=libjemalloc.so.2 \
    MALLOC_CONF=background_thread:true,dirty_decay_ms:1000,muzzy_decay_ms:0
COPY --from=deps /opt/venv /opt/venv
COPY --from=app /opt/tire2d /opt/tire2d

USER tire2d
WORKDIR /home/tire2d
EXPOSE 5006

HEALTHCHECK --interval=30s --timeout=5s --start-period=20s --retries=3 \
    CMD ["python", "-c", "import sys, urllib.request; sys.exit(0 if urllib.request.urlopen('http://127.0.0.1:5006/liveness', timeout=4).status == 200 else 1)"]

# tire2d serve closes its sessions and exits 0 on SIGTERM (also as PID 1): docker stop is clean
CMD ["tire2d", "serve", "--port", "5006", "--address", "0.0.0.0"]
