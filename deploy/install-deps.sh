#!/bin/sh
# Installs every Debian 12 package that Tessera's build, tests and tools need.
# Idempotent; run as root on a fresh (even minimal) Debian 12.
set -eu
export DEBIAN_FRONTEND=noninteractive
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends \
  build-essential cmake ninja-build ccache git pkg-config ca-certificates clang-format \
  libtbb-dev libembree-dev libopenexr-dev libimath-dev openexr \
  libprotobuf-dev protobuf-compiler libgrpc++-dev protobuf-compiler-grpc \
  libsqlite3-dev libcli11-dev libspdlog-dev libfmt-dev libtinyobjloader-dev libpng-dev \
  libopenimageio-dev openimageio-tools libgtest-dev libgmock-dev libbenchmark-dev \
  gnuplot-nox openssl libssl-dev python3 procps \
  python3-yaml systemd iproute2 clang libclang-rt-14-dev
# python3-yaml: tests/deploy parses the Kubernetes manifests. systemd: its systemd-analyze
# verifies and rates the units in deploy/systemd (tests/deploy); a minimal Debian lacks it.
# iproute2: ip netns and tc for the chaos run's network faults (tests/chaos).
# clang, libclang-rt-14-dev: libFuzzer and the address/undefined sanitizers for tests/fuzz/run.sh
# (gcc has no libFuzzer; the runtime is only a Recommends of clang, so it is named here).
