#!/bin/sh
# The compose farm end to end on this machine: builds the image (base made by debootstrap, no
# public registry), starts deploy/compose.yaml (a master and three workers on the host network),
# submits a 12-frame job from the host, kills a worker container while the job runs, checks that
# the job still finishes with every frame and that a frame's pixels equal an in-process render,
# restarts the master and finds the job in its persistent store, then tears everything down.
#   sh deploy/test-compose.sh        (as root, after sh deploy/build.sh; ~2-4 min with warm caches)
# Installs podman, podman-compose, runc and debootstrap if they are missing. Not part of CI.
# TESSERA_SKIP_BUILD=1 uses an existing $TESSERA_IMAGE instead of building it.
set -eu
cd "$(dirname "$0")/.."
REPO=$(pwd)
TESSERA=${TESSERA:-$REPO/build/node/tessera}
IMAGE=${TESSERA_IMAGE:-localhost/tessera:0.1.0}
PROJECT=tessera-test
START=$(date +%s)

say() { printf '[test-compose %3ds] %s\n' "$(($(date +%s) - START))" "$*"; }
fail() { say "FAIL: $*"; exit 1; }

[ -x "$TESSERA" ] || fail "no host binary at $TESSERA (run sh deploy/build.sh first)"
missing=""
for tool in podman podman-compose runc debootstrap; do
  command -v "$tool" >/dev/null 2>&1 || missing="$missing $tool"
done
if [ -n "$missing" ]; then
  say "installing$missing"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
    podman podman-compose runc debootstrap >/dev/null
fi

WORK=$(mktemp -d /var/tmp/tessera-compose.XXXXXX)
# This machine's kernel needs runc (crun refuses its cgroup set-up) and these ulimits.
cat > "$WORK/containers.conf" <<'CONF'
[containers]
default_ulimits = ["nofile=1024:1024", "nproc=1024:1024"]
[engine]
runtime = "runc"
CONF
export CONTAINERS_CONF="$WORK/containers.conf"

free_port() {
  python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}
export TESSERA_IMAGE="$IMAGE" TESSERA_TOKENS="$WORK/tokens" TESSERA_OUTPUT="$WORK/output"
export TESSERA_SCENES="$REPO/scenes" TESSERA_HOST=127.0.0.1 TESSERA_PORT="$(free_port)"
export TESSERA_WORKER1_HEALTH="$(free_port)" TESSERA_WORKER2_HEALTH="$(free_port)"
export TESSERA_WORKER3_HEALTH="$(free_port)"
MASTER="127.0.0.1:$TESSERA_PORT"
compose() { podman-compose -p "$PROJECT" -f "$REPO/deploy/compose.yaml" "$@"; }

cleanup() {
  status=$?
  if [ "$status" -ne 0 ]; then
    for name in master worker-1 worker-2 worker-3; do
      echo "--- ${PROJECT}_${name}_1 log (last lines)"
      podman logs --tail 15 "${PROJECT}_${name}_1" 2>&1 || true
    done
  fi
  compose down -v >/dev/null 2>&1 || true
  podman volume rm -f "${PROJECT}_tessera-data" >/dev/null 2>&1 || true
  rm -rf "$WORK"
  say "torn down (exit $status)"
}
trap cleanup EXIT INT TERM

if [ "${TESSERA_SKIP_BUILD:-0}" = 1 ]; then
  podman image exists "$IMAGE" || fail "TESSERA_SKIP_BUILD=1 but there is no image $IMAGE"
  say "using the existing image $IMAGE (TESSERA_SKIP_BUILD=1)"
else
  say "base image"
  sh deploy/make-base-image.sh
  say "image $IMAGE"
  CCACHE_HOST_DIR=${CCACHE_HOST_DIR:-$(ccache -k cache_dir 2>/dev/null || echo "$HOME/.cache/ccache")}
  mkdir -p "$CCACHE_HOST_DIR"
  BUILD_START=$(date +%s)
  podman build -q --format docker --network host -v "$CCACHE_HOST_DIR:/ccache:z" \
    -f deploy/Containerfile -t "$IMAGE" . >/dev/null
  say "image built in $(($(date +%s) - BUILD_START)) s"
fi
say "image size $(podman image inspect "$IMAGE" --format '{{.Size}}') bytes"
[ "$(podman image inspect "$IMAGE" --format '{{.Config.User}}')" = tessera ] || fail "image runs as root"
podman image inspect "$IMAGE" --format '{{.Config.Healthcheck.Test}}' | grep -q "tessera health" \
  || fail "image has no HEALTHCHECK"

mkdir -p "$WORK/tokens" "$WORK/output"
umask 077
printf 'TESSERA_CLIENT_TOKEN=%s\n' "$(openssl rand -hex 24)" > "$WORK/tokens/client.env"
printf 'TESSERA_WORKER_TOKEN=%s\n' "$(openssl rand -hex 24)" > "$WORK/tokens/worker.env"
umask 022
chown 10001:10001 "$WORK/output"  # the image's tessera user writes the frames
export TESSERA_CLIENT_TOKEN="$(cut -d= -f2 "$WORK/tokens/client.env")"

say "farm up: master on $MASTER, three workers"
compose up -d >/dev/null 2>&1 || fail "podman-compose up failed"
deadline=$(($(date +%s) + 60))
until "$TESSERA" health "$MASTER" --quiet; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "master not SERVING after 60 s"
  sleep 1
done
for port in "$TESSERA_WORKER1_HEALTH" "$TESSERA_WORKER2_HEALTH" "$TESSERA_WORKER3_HEALTH"; do
  until "$TESSERA" health "127.0.0.1:$port" --service readiness --quiet; do
    [ "$(date +%s)" -lt "$deadline" ] || fail "worker on health port $port not ready"
    sleep 1
  done
done
podman healthcheck run "${PROJECT}_master_1" >/dev/null || fail "master HEALTHCHECK failed"
podman healthcheck run "${PROJECT}_worker-1_1" >/dev/null || fail "worker HEALTHCHECK failed"
[ "$(podman exec "${PROJECT}_master_1" id -u)" = 10001 ] || fail "master runs as root"
if podman exec "${PROJECT}_master_1" touch /probe 2>/dev/null; then fail "root is writable"; fi
say "master and workers SERVING; container healthchecks pass; uid 10001; read-only root"

JOB=$("$TESSERA" submit scenes/motion-blur.txtpb --master "$MASTER" -o compose/ball.####.exr)
say "submitted $JOB (12 frames of scenes/motion-blur.txtpb)"
deadline=$(($(date +%s) + 300))
while :; do
  line=$("$TESSERA" status "$JOB" --master "$MASTER")
  done_tiles=$(echo "$line" | sed -n 's/.* \([0-9]*\)\/\([0-9]*\) tiles.*/\1/p')
  total_tiles=$(echo "$line" | sed -n 's/.* \([0-9]*\)\/\([0-9]*\) tiles.*/\2/p')
  [ -n "$done_tiles" ] && [ "$done_tiles" -ge $((total_tiles / 4)) ] && break
  echo "$line" | grep -q -E "DONE|FAILED|CANCELLED" && fail "job ended before a worker was killed: $line"
  [ "$(date +%s)" -lt "$deadline" ] || fail "no progress: $line"
  sleep 1
done
podman kill "${PROJECT}_worker-2_1" >/dev/null
say "killed worker-2 at: $line"
"$TESSERA" watch "$JOB" --master "$MASTER" > "$WORK/watch.log" || fail "job did not finish: $(tail -1 "$WORK/watch.log")"
say "job finished: $(tail -1 "$WORK/watch.log")"
say "worker-2 after the kill: $(podman inspect "${PROJECT}_worker-2_1" --format '{{.State.Status}}, restarts {{.RestartCount}}')"

frames=$(ls "$WORK/output/compose/" | grep -c '^ball\.[0-9]*\.exr$' || true)
[ "$frames" -eq 12 ] || fail "$frames of 12 frames in the output folder"
"$TESSERA" render scenes/motion-blur.txtpb --in-process --frame 5 -o "$WORK/ref.####.exr" --quiet
idiff -fail 0 -warn 0 "$WORK/output/compose/ball.0005.exr" "$WORK/ref.0005.exr" >/dev/null \
  || fail "frame 5 differs from the in-process render"
say "12 frames written to the host folder; frame 5 equals the in-process render pixel for pixel"

podman restart "${PROJECT}_master_1" >/dev/null
deadline=$(($(date +%s) + 60))
until "$TESSERA" health "$MASTER" --quiet; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "restarted master not SERVING"
  sleep 1
done
"$TESSERA" status --all --master "$MASTER" | grep -q "$JOB .*DONE" || fail "job lost on restart"
say "restarted master still knows $JOB as DONE (persistent volume)"
say "PASS in $(($(date +%s) - START)) s"
