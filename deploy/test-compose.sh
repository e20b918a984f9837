#!/bin/sh
# The compose farm end to end on this machine: builds the image (base made by debootstrap, no
# public registry), starts deploy/compose.yaml (a master and three workers on the host network),
# submits a 12-frame job from the host, kills a worker container's process while the job runs,
# checks that the job still finishes with every frame, that a frame's pixels equal an in-process
# render and that the fetched frames equal the written ones, that the killed worker was restarted
# by its restart policy, that /metrics (client token only) counts the job's tiles and that the
# web monitor signs in with the client token and lists the job, restarts the master and finds the job in its persistent store, then
# tears everything down.
#   sh deploy/test-compose.sh        (as root, after sh deploy/build.sh)
# Installs podman, podman-compose, runc and debootstrap if they are missing. Not part of CI: a
# cold image build compiles the whole project in a container. TESSERA_SKIP_BUILD=1 uses an
# existing $TESSERA_IMAGE instead of building it.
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
export TESSERA_MONITOR_PORT="$(free_port)" TESSERA_METRICS_PORT="$(free_port)"
MASTER="127.0.0.1:$TESSERA_PORT"
MONITOR="http://127.0.0.1:$TESSERA_MONITOR_PORT"
METRICS="http://127.0.0.1:$TESSERA_METRICS_PORT/metrics"
# Debian 12's podman-compose 1.0.3 puts host-network containers on its project network as well;
# the wrapper takes that back out (see it). With a newer podman-compose it changes nothing.
compose() {
  podman-compose --podman-path "$REPO/deploy/podman-host-network.sh" -p "$PROJECT" \
    -f "$REPO/deploy/compose.yaml" "$@"
}
container() { echo "${PROJECT}_$1_1"; }

cleanup() {
  status=$?
  if [ "$status" -ne 0 ]; then
    for name in master worker-1 worker-2 worker-3; do
      echo "--- ${PROJECT}_${name}_1 log (last lines)"
      podman logs --tail 15 "${PROJECT}_${name}_1" 2>&1 || true
    done
    [ -f "$WORK/up.log" ] && { echo "--- podman-compose up (last lines)"; tail -20 "$WORK/up.log"; }
  fi
  # rm -v takes the containers' anonymous volumes along (the image's /data on the workers,
  # their /cache); podman-compose 1.0.3's down -v leaves those behind.
  for name in master worker-1 worker-2 worker-3; do
    podman rm -f -v "$(container "$name")" >/dev/null 2>&1 || true
  done
  compose down -v >/dev/null 2>&1 || true
  podman volume rm -f "${PROJECT}_tessera-data" >/dev/null 2>&1 || true
  podman network rm -f "${PROJECT}_default" >/dev/null 2>&1 || true
  left=$(podman ps -a -q --filter "label=io.podman.compose.project=$PROJECT" | wc -l)
  volumes=$(podman volume ls -q | wc -l)
  rm -rf "$WORK"
  say "torn down (exit $status; $left containers of $PROJECT left, $volumes volumes on the host)"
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
  # Niced: the builder compiles the whole project, with the host's ccache mounted.
  nice -n 10 podman build --format docker --network host -v "$CCACHE_HOST_DIR:/ccache:z" \
    -f deploy/Containerfile -t "$IMAGE" . > "$WORK/build.log" 2>&1 \
    || { tail -30 "$WORK/build.log"; fail "podman build failed"; }
  say "image built in $(($(date +%s) - BUILD_START)) s: $(grep -c '^\[[0-9]*/[0-9]*\] Building' \
    "$WORK/build.log") objects compiled (through ccache), $(grep -c 'Using cache' "$WORK/build.log") steps cached"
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

say "farm up: master on $MASTER (monitor :$TESSERA_MONITOR_PORT, metrics" \
  ":$TESSERA_METRICS_PORT), three workers"
# podman-compose 1.0.3 exits 0 even when a container failed to start: look at each one.
compose up -d > "$WORK/up.log" 2>&1 || fail "podman-compose up failed"
for name in master worker-1 worker-2 worker-3; do
  [ "$(podman inspect "$(container "$name")" --format '{{.State.Status}}' 2>/dev/null)" = running ] \
    || fail "container $(container "$name") is not running after up"
done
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
# Without systemd as PID 1 podman schedules no health checks; run each service's on demand.
for name in master worker-1 worker-2 worker-3; do
  podman healthcheck run "$(container "$name")" >/dev/null || fail "$name health check failed"
done
[ "$(podman exec "$(container master)" id -u)" = 10001 ] || fail "master runs as root"
if podman exec "$(container master)" touch /probe 2>/dev/null; then fail "root is writable"; fi
say "master and workers SERVING; container healthchecks pass; uid 10001; read-only root"

# 128 samples per pixel: long enough (about 25 s of one core) for a worker to die mid-job.
SPP=128
JOB=$("$TESSERA" submit scenes/motion-blur.txtpb --spp "$SPP" --master "$MASTER" \
  -o compose/ball.####.exr)
JOB_START=$(date +%s)
say "submitted $JOB (12 frames of scenes/motion-blur.txtpb at $SPP spp)"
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
# SIGKILL to the worker's process from outside, as a crash (podman kill would count as a stop
# by the user, which no restart policy undoes).
kill -KILL "$(podman inspect "$(container worker-2)" --format '{{.State.Pid}}')"
say "killed worker-2's process at: $line"
"$TESSERA" watch "$JOB" --master "$MASTER" > "$WORK/watch.log" || fail "job did not finish: $(tail -1 "$WORK/watch.log")"
say "job finished $(($(date +%s) - JOB_START)) s after submit: $(tail -1 "$WORK/watch.log")"
restarts=$(podman inspect "$(container worker-2)" --format '{{.RestartCount}}')
[ "$restarts" -ge 1 ] || fail "worker-2 was not restarted (restart policy)"
deadline=$(($(date +%s) + 60))
until "$TESSERA" health "127.0.0.1:$TESSERA_WORKER2_HEALTH" --service readiness --quiet; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "restarted worker-2 not ready again"
  sleep 1
done
say "worker-2 restarted by its policy ($restarts restart) and ready again"

frames=$(ls "$WORK/output/compose/" | grep -c '^ball\.[0-9]*\.exr$' || true)
[ "$frames" -eq 12 ] || fail "$frames of 12 frames in the output folder"
"$TESSERA" render scenes/motion-blur.txtpb --in-process --spp "$SPP" --frame 5 -o "$WORK/ref.####.exr" --quiet
idiff -fail 0 -warn 0 "$WORK/output/compose/ball.0005.exr" "$WORK/ref.0005.exr" >/dev/null \
  || fail "frame 5 differs from the in-process render"
exrheader "$WORK/output/compose/ball.0005.exr" | grep -q "dataWindow.*(0 0) - (191 127)" \
  || fail "frame 5 is not 192x128"
say "12 frames written to the host folder; frame 5 equals the in-process render pixel for pixel"
"$TESSERA" fetch "$JOB" --master "$MASTER" -o "$WORK/fetched" >/dev/null || fail "fetch failed"
for frame in "$WORK"/output/compose/ball.*.exr; do
  cmp -s "$frame" "$WORK/fetched/compose/$(basename "$frame")" \
    || fail "fetched $(basename "$frame") differs from the written one"
done
say "tessera fetch from the host: the 12 frames byte for byte"

# The counters start at zero with the master, so this comes before its restart.
http_code() { curl -s -o "$WORK/http.body" -w '%{http_code}' "$@"; }
code=$(http_code "$METRICS")
[ "$code" = 401 ] || fail "/metrics without a token answered $code, not 401"
code=$(http_code -H "Authorization: Bearer $(cut -d= -f2 "$WORK/tokens/worker.env")" "$METRICS")
[ "$code" = 401 ] || fail "/metrics with the worker token answered $code, not 401"
code=$(http_code -H "Authorization: Bearer $TESSERA_CLIENT_TOKEN" "$METRICS")
[ "$code" = 200 ] || fail "/metrics with the client token answered $code, not 200"
accepted=$(awk '$1 == "tessera_tiles_accepted_total" { print $2 }' "$WORK/http.body")
job_tiles=$(tail -1 "$WORK/watch.log" | sed -n 's/.* [0-9]*\/\([0-9]*\) tiles.*/\1/p')
[ -n "$accepted" ] && [ -n "$job_tiles" ] && [ "$(awk "BEGIN { print ($accepted == $job_tiles) }")" = 1 ] \
  || fail "tessera_tiles_accepted_total is '$accepted', the job has '$job_tiles' tiles"
say "/metrics: 401 without a token and with the worker token; with the client token" \
  "tessera_tiles_accepted_total $accepted = the job's $job_tiles tiles"

code=$(http_code "$MONITOR/login")
[ "$code" = 200 ] || fail "the monitor's sign-in page answered $code"
grep -q 'name="token"' "$WORK/http.body" || fail "the sign-in page has no token field"
code=$(http_code "$MONITOR/jobs")
[ "$code" = 303 ] || fail "the jobs page without signing in answered $code"
# As a browser does: the form posted from the monitor's own origin, then the session cookie.
code=$(http_code -c "$WORK/cookies" -H "Origin: $MONITOR" --data-urlencode "token=$TESSERA_CLIENT_TOKEN" \
  "$MONITOR/login")
[ "$code" = 303 ] || fail "signing in with the client token answered $code"
code=$(http_code -b "$WORK/cookies" "$MONITOR/jobs")
[ "$code" = 200 ] || fail "the jobs page after signing in answered $code"
grep -q "data-job=\"$JOB\"" "$WORK/http.body" || fail "the monitor's jobs page does not list $JOB"
code=$(http_code -H "Authorization: Bearer $TESSERA_CLIENT_TOKEN" "$MONITOR/jobs")
[ "$code" = 200 ] && grep -q "data-job=\"$JOB\"" "$WORK/http.body" \
  || fail "the jobs page with the bearer token answered $code without $JOB"
say "web monitor: sign-in page 200; signed in with the client token (cookie, and bearer), the" \
  "jobs page lists $JOB"

# (podman, without systemd, complains here that it cannot schedule the health check again.)
podman restart "$(container master)" >/dev/null 2>"$WORK/restart.log" \
  || { cat "$WORK/restart.log"; fail "podman restart of the master failed"; }
deadline=$(($(date +%s) + 60))
until "$TESSERA" health "$MASTER" --quiet; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "restarted master not SERVING"
  sleep 1
done
"$TESSERA" status --all --master "$MASTER" | grep -q "$JOB .*DONE" || fail "job lost on restart"
say "restarted master still knows $JOB as DONE (persistent volume)"
say "PASS in $(($(date +%s) - START)) s"
