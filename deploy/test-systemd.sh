#!/bin/sh
# The systemd units of deploy/systemd run under a real systemd, installed the way docs/DEPLOY.md
# says: a container of the Tessera image with systemd as PID 1 stands in for a LAN machine (its
# own network namespace, loopback only). It runs systemd-sysusers and systemd-tmpfiles with the
# two files, writes the master's and the worker's token files, starts tessera-master and
# tessera-worker@127.0.0.1:7070, checks what the hardening does to the running processes (user,
# no capabilities, seccomp, no new privileges, read-only root, Nice 19 for the worker), renders a
# job through them, rates the loaded units with systemd-analyze security, checks that a worker
# with a refused token is not restarted, and that the master's state survives a stop and start.
#   sh deploy/test-systemd.sh     (as root; needs $TESSERA_IMAGE, made by deploy/test-compose.sh)
# Not part of CI (it needs a container engine and a Debian mirror for the systemd package).
set -eu
cd "$(dirname "$0")/.."
REPO=$(pwd)
IMAGE=${TESSERA_IMAGE:-localhost/tessera:0.1.0}
TEST_IMAGE=localhost/tessera-systemd-test:latest
NAME=tessera-systemd-test
START=$(date +%s)

say() { printf '[test-systemd %3ds] %s\n' "$(($(date +%s) - START))" "$*"; }
fail() { say "FAIL: $*"; exit 1; }

podman image exists "$IMAGE" || fail "no image $IMAGE (run sh deploy/test-compose.sh first)"
WORK=$(mktemp -d /var/tmp/tessera-systemd.XXXXXX)
# This machine's kernel needs runc (crun refuses its cgroup set-up) and these ulimits.
cat > "$WORK/containers.conf" <<'CONF'
[containers]
default_ulimits = ["nofile=1024:1024", "nproc=1024:1024"]
[engine]
runtime = "runc"
CONF
export CONTAINERS_CONF="$WORK/containers.conf"

cleanup() {
  status=$?
  if [ "$status" -ne 0 ]; then
    podman exec "$NAME" journalctl -u 'tessera-*' --no-pager 2>/dev/null | tail -30 || true
  fi
  podman rm -f -v "$NAME" >/dev/null 2>&1 || true
  rm -rf "$WORK"
  say "torn down (exit $status)"
}
trap cleanup EXIT INT TERM

# The image's own tessera user is removed, so that systemd-sysusers has to make it.
cat > "$WORK/Containerfile" <<EOF
FROM $IMAGE
USER root
RUN apt-get update -q \\
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends systemd dbus \\
 && rm -rf /var/lib/apt/lists/* /var/cache/apt/archives/*.deb \\
 && userdel tessera && mkdir -p /etc/sysusers.d /etc/tmpfiles.d
ENTRYPOINT []
CMD ["/lib/systemd/systemd"]
EOF
nice -n 10 podman build --network host -f "$WORK/Containerfile" -t "$TEST_IMAGE" "$WORK" \
  > "$WORK/build.log" 2>&1 || { tail -20 "$WORK/build.log"; fail "podman build failed"; }
say "image $TEST_IMAGE: $IMAGE with systemd"

podman run -d --name "$NAME" --network none --systemd=always \
  -v "$REPO/deploy/systemd:/units:ro" -v "$REPO/scenes:/scenes:ro" "$TEST_IMAGE" \
  > /dev/null 2> "$WORK/run.log" || { cat "$WORK/run.log"; fail "podman run failed"; }
inside() { podman exec "$NAME" "$@"; }
deadline=$(($(date +%s) + 60))
until [ "$(inside systemctl is-system-running 2>/dev/null)" = running ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "systemd in the container: $(inside systemctl is-system-running)"
  sleep 1
done
say "systemd is running in $NAME (network: loopback only)"

# The install steps of docs/DEPLOY.md, as written there.
CLIENT_TOKEN=$(openssl rand -hex 24)
WORKER_TOKEN=$(openssl rand -hex 24)
inside sh -eu -c '
  install -m 0644 /units/tessera.sysusers.conf /etc/sysusers.d/tessera.conf
  install -m 0644 /units/tessera.tmpfiles.conf /etc/tmpfiles.d/tessera.conf
  systemd-sysusers && systemd-tmpfiles --create
  install -m 0644 /units/tessera-*.service /etc/systemd/system/
  umask 027
  printf "TESSERA_CLIENT_TOKEN=%s\nTESSERA_WORKER_TOKEN=%s\n" "$1" "$2" > /etc/tessera/master.env
  printf "TESSERA_WORKER_TOKEN=%s\n" "$2" > /etc/tessera/worker.env
  chgrp tessera /etc/tessera/master.env /etc/tessera/worker.env
  cp -r /scenes/. /srv/tessera/scenes/
  systemctl daemon-reload' sh "$CLIENT_TOKEN" "$WORKER_TOKEN" || fail "install steps failed"
inside getent passwd tessera > /dev/null || fail "systemd-sysusers made no tessera user"
say "installed: user $(inside id tessera), token files root:tessera 0640"

WORKER=tessera-worker@127.0.0.1:7070.service
inside systemctl start tessera-master || fail "tessera-master did not start"
deadline=$(($(date +%s) + 60))
until inside tessera health 127.0.0.1:7070 --quiet 2>/dev/null; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "tessera-master not SERVING"
  sleep 1
done
inside systemctl start "$WORKER" || fail "$WORKER did not start"
client() { podman exec -e TESSERA_CLIENT_TOKEN="$CLIENT_TOKEN" "$NAME" tessera "$@"; }
until client workers 2>/dev/null | grep -q threads; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "the worker did not register"
  sleep 1
done
say "tessera-master SERVING on 127.0.0.1:7070, $WORKER registered"

# What the hardening does to the running processes.
for unit in tessera-master.service "$WORKER"; do
  pid=$(inside systemctl show -p MainPID --value "$unit")
  status=$(inside cat "/proc/$pid/status")
  for want in "Uid:	$(inside id -u tessera)	" "NoNewPrivs:	1" "Seccomp:	2" "CapEff:	0000000000000000" \
    "CapBnd:	0000000000000000"; do
    echo "$status" | grep -q "^$want" || fail "$unit: no '$want' in /proc/$pid/status"
  done
  inside awk '$5 == "/" { print $6 }' "/proc/$pid/mountinfo" | grep -q '^ro' || fail "$unit: / is writable"
  rating=$(inside systemd-analyze security "$unit" 2>&1 | tail -1)
  exposure=$(echo "$rating" | sed -n 's/.*Overall exposure level for .*: \([0-9.]*\) .*/\1/p')
  [ -n "$exposure" ] || fail "$unit: systemd-analyze security gave no rating: $rating"
  awk "BEGIN { exit !($exposure <= 4.0) }" || fail "$unit: exposure $exposure > 4.0"
  say "$unit: pid $pid as tessera, no capabilities, seccomp, no new privileges, read-only /; exposure $exposure"
done
nice=$(inside awk '{ print $19 }' "/proc/$(inside systemctl show -p MainPID --value "$WORKER")/stat")
[ "$nice" = 19 ] || fail "the worker runs at nice $nice, not 19"
say "the worker runs at nice 19"

JOB=$(client submit /scenes/motion-blur.txtpb --master 127.0.0.1:7070 -o lan/ball.####.exr)
client watch "$JOB" --master 127.0.0.1:7070 > "$WORK/watch.log" || fail "job failed: $(tail -1 "$WORK/watch.log")"
frames=$(inside sh -c 'ls /srv/tessera/output/lan | grep -c "^ball\.[0-9]*\.exr$"')
[ "$frames" = 12 ] || fail "$frames of 12 frames in /srv/tessera/output/lan"
owner=$(inside stat -c %U /srv/tessera/output/lan/ball.0005.exr)
[ "$owner" = tessera ] || fail "frames owned by $owner"
say "$JOB: $(tail -1 "$WORK/watch.log"); 12 frames in /srv/tessera/output/lan, owned by tessera"

# A refused worker token ends the worker with status 2, which the unit does not restart.
inside sh -c 'cp /etc/tessera/worker.env /etc/tessera/worker.env.good &&
  echo TESSERA_WORKER_TOKEN=not-the-worker-token > /etc/tessera/worker.env'
inside systemctl restart "$WORKER"
deadline=$(($(date +%s) + 60))
until [ "$(inside systemctl show -p ActiveState --value "$WORKER")" = failed ]; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "a worker with a wrong token is $(inside systemctl show -p ActiveState --value "$WORKER")"
  sleep 1
done
sleep 5  # RestartSec=2: a restart would have happened by now
shown=$(inside systemctl show -p ExecMainStatus -p NRestarts -p ActiveState "$WORKER" | tr '\n' ' ')
echo "$shown" | grep -q "ExecMainStatus=2 " || fail "wrong token: $shown"
echo "$shown" | grep -q "NRestarts=0 " || fail "wrong token: $shown"
echo "$shown" | grep -q "ActiveState=failed" || fail "wrong token: $shown"
inside mv /etc/tessera/worker.env.good /etc/tessera/worker.env
say "a worker with a wrong token exits 2 and stays down: $shown"

inside systemctl stop tessera-master
[ "$(inside systemctl show -p Result --value tessera-master)" = success ] || fail "the master did not stop cleanly"
inside systemctl start tessera-master
deadline=$(($(date +%s) + 60))
until inside tessera health 127.0.0.1:7070 --quiet 2>/dev/null; do
  [ "$(date +%s)" -lt "$deadline" ] || fail "tessera-master not SERVING after a restart"
  sleep 1
done
client status --all --master 127.0.0.1:7070 | grep -q "$JOB .*DONE" || fail "job lost on restart"
say "tessera-master stopped cleanly and started again with $JOB DONE (/var/lib/tessera)"
say "PASS in $(($(date +%s) - START)) s"
