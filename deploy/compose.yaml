# Three tire2d containers behind nginx (session affinity, websocket upgrade), on port 8080.
#   docker build -t tire2d .          # from the repository root
#   docker compose -f deploy/compose.yaml up
# then open http://HOST:8080/. Set TIRE2D_ALLOW_WEBSOCKET_ORIGIN to the host and port your
# users type in the address bar (below: localhost:8080). Not run here (see docs/deploy.md).
x-tire2d: &tire2d
  image: tire2d
  restart: unless-stopped
  environment:
    TIRE2D_ALLOW_WEBSOCKET_ORIGIN: "localhost:8080,127.0.0.1:8080"
    TIRE2D_NUM_PROCS: "1"
  expose:
    - "5006"

services:
  tire2d-1: *tire2d
  tire2d-2: *tire2d
  tire2d-3: *tire2d
  proxy:
    image: nginx:1.27
    depends_on: [tire2d-1, tire2d-2, tire2d-3]
    ports:
      - "8080:8080"
    volumes:
      - ./nginx.conf:/etc/nginx/conf.d/default.conf:ro
