#!/bin/sh
# Makes the base image localhost/debian-minbase:bookworm with debootstrap, so that no image is
# pulled from a public registry. Idempotent: does nothing when the image exists already.
#   sh deploy/container/make-base-image.sh [MIRROR]
set -eu
IMAGE=localhost/debian-minbase:bookworm
MIRROR=${1:-http://deb.debian.org/debian}
PODMAN=${PODMAN:-podman}
if $PODMAN image exists "$IMAGE"; then
  echo "base image $IMAGE exists"
  exit 0
fi
ROOT=$(mktemp -d /var/tmp/tessera-minbase.XXXXXX)
trap 'rm -rf "$ROOT"' EXIT
debootstrap --variant=minbase bookworm "$ROOT" "$MIRROR"
# apt in the image needs no cache of the host's lists; keep the image small.
rm -rf "$ROOT"/var/lib/apt/lists/* "$ROOT"/var/cache/apt/archives/*.deb
tar -C "$ROOT" -c . | $PODMAN import - "$IMAGE"
echo "base image $IMAGE made from $MIRROR"
