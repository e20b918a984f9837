# A whole farm on one machine from the image: a master with a persistent job store and three
# workers, on the host network. deploy/test-compose.sh runs it end to end; by hand:
#   TESSERA_TOKENS=DIR podman-compose --podman-path deploy/podman-host-network.sh \
#     -f deploy/compose.yaml up -d
# (the wrapper works around Debian 12's podman-compose 1.0.3, which cannot start host-network
# containers; a newer podman-compose or docker compose needs no --podman-path).
# DIR holds two token files (KEY=value lines, mode 0600): client.env with TESSERA_CLIENT_TOKEN
# and worker.env with TESSERA_WORKER_TOKEN. The master reads both; workers only theirs.
# Frames land in TESSERA_OUTPUT (a host folder writable by uid 10001); scenes and their assets
# are read from TESSERA_SCENES. The master listens on TESSERA_HOST:TESSERA_PORT, loopback by
# default: give TESSERA_HOST=0.0.0.0 to let other machines in (and see docs/DEPLOY.md on TLS).
# The master also serves the web monitor on TESSERA_HOST:TESSERA_MONITOR_PORT (default 7074; sign in
# with the client token) and Prometheus /metrics on TESSERA_HOST:TESSERA_METRICS_PORT (default 7075;
# every scrape sends Authorization: Bearer <client token>). Both are plain HTTP: keep them on
# loopback or a private address (docs/DEPLOY.md). On the host network they need no port mapping.
# The health checks run on the engine's schedule (podman needs systemd for that; without it, `podman healthcheck run NAME`).
name: tessera

x-common: &common
  image: ${TESSERA_IMAGE:-localhost/tessera:0.1.0}
  network_mode: host
  read_only: true
  tmpfs: [/tmp]
  ulimits:
    nofile: { soft: 1024, hard: 1024 }
    nproc: { soft: 1024, hard: 1024 }
  restart: unless-stopped

x-worker: &worker
  <<: *common
  env_file: ["${TESSERA_TOKENS:-./tokens}/worker.env"]
  depends_on: [master]
  volumes: [/cache]

services:
  master:
    <<: *common
    env_file: ["${TESSERA_TOKENS:-./tokens}/client.env", "${TESSERA_TOKENS:-./tokens}/worker.env"]
    command: ["master", "--listen", "${TESSERA_HOST:-127.0.0.1}:${TESSERA_PORT:-7070}",
              "--data", "/data/store", "--output-root", "/data/output",
              "--asset-root", "/data/scenes",
              "--monitor-listen", "${TESSERA_HOST:-127.0.0.1}:${TESSERA_MONITOR_PORT:-7074}",
              "--metrics-listen", "${TESSERA_HOST:-127.0.0.1}:${TESSERA_METRICS_PORT:-7075}"]
    environment:
      TESSERA_HEALTH: "127.0.0.1:${TESSERA_PORT:-7070}"
    volumes:
      - tessera-data:/data
      - ${TESSERA_OUTPUT:-./output}:/data/output
      - ${TESSERA_SCENES:-../scenes}:/data/scenes:ro
    healthcheck:
      test: ["CMD", "/usr/local/bin/tessera", "health", "127.0.0.1:${TESSERA_PORT:-7070}", "--quiet"]
      interval: 5s
      timeout: 5s
      retries: 3
      start_period: 5s

  worker-1:
    <<: *worker
    command: ["worker", "--master", "127.0.0.1:${TESSERA_PORT:-7070}", "--threads", "1",
              "--cache", "/cache", "--health-listen", "127.0.0.1:${TESSERA_WORKER1_HEALTH:-7071}"]
    environment:
      TESSERA_HEALTH: "127.0.0.1:${TESSERA_WORKER1_HEALTH:-7071}"
    healthcheck:
      test: ["CMD", "/usr/local/bin/tessera", "health", "127.0.0.1:${TESSERA_WORKER1_HEALTH:-7071}", "--quiet"]
      interval: 5s
      timeout: 5s
      retries: 3

  worker-2:
    <<: *worker
    command: ["worker", "--master", "127.0.0.1:${TESSERA_PORT:-7070}", "--threads", "1",
              "--cache", "/cache", "--health-listen", "127.0.0.1:${TESSERA_WORKER2_HEALTH:-7072}"]
    environment:
      TESSERA_HEALTH: "127.0.0.1:${TESSERA_WORKER2_HEALTH:-7072}"
    healthcheck:
      test: ["CMD", "/usr/local/bin/tessera", "health", "127.0.0.1:${TESSERA_WORKER2_HEALTH:-7072}", "--quiet"]
      interval: 5s
      timeout: 5s
      retries: 3

  worker-3:
    <<: *worker
    command: ["worker", "--master", "127.0.0.1:${TESSERA_PORT:-7070}", "--threads", "1",
              "--cache", "/cache", "--health-listen", "127.0.0.1:${TESSERA_WORKER3_HEALTH:-7073}"]
    environment:
      TESSERA_HEALTH: "127.0.0.1:${TESSERA_WORKER3_HEALTH:-7073}"
    healthcheck:
      test: ["CMD", "/usr/local/bin/tessera", "health", "127.0.0.1:${TESSERA_WORKER3_HEALTH:-7073}", "--quiet"]
      interval: 5s
      timeout: 5s
      retries: 3

volumes:
  tessera-data:
