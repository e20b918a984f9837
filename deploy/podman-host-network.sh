#!/bin/sh
# podman, for Debian 12's podman-compose 1.0.3: that release adds its project network
# (`--net PROJECT_default --network-alias SERVICE`) to every container, even one with
# `network_mode: host`, and podman refuses the pair ("cannot set multiple networks without bridge
# network mode"; podman-compose issues 397 and 1186). For a `podman run|create` that has
# `--network host`, this drops those two options and runs podman with the rest unchanged:
#   podman-compose --podman-path deploy/podman-host-network.sh -f deploy/compose.yaml up -d
# PODMAN names the real podman (default: podman on PATH).
set -eu
PODMAN=${PODMAN:-podman}
host_network=0
previous=""
for argument in "$@"; do
  case "$previous $argument" in
  "--network host" | *" --network=host") host_network=1 ;;
  esac
  previous=$argument
done
if [ "$host_network" = 1 ]; then
  # Rotate the arguments once through "$@", leaving out each --net/--network-alias and its value.
  count=$#
  skip=0
  while [ "$count" -gt 0 ]; do
    argument=$1
    shift
    count=$((count - 1))
    if [ "$skip" = 1 ]; then
      skip=0
      continue
    fi
    case "$argument" in
    --net | --network-alias) skip=1 ;;
    --network-alias=*) ;;
    *) set -- "$@" "$argument" ;;
    esac
  done
fi
exec "$PODMAN" "$@"
