#!/bin/sh
# Installs everything, builds, and runs every test (CI runs exactly this).
set -eu
cd "$(dirname "$0")/.."
sh deploy/install-deps.sh
sh deploy/build.sh
ctest --test-dir build --output-on-failure -j 2 --timeout 900
# A short fuzz run: the clang build of the four fuzz targets in build-fuzz/ (ccache) and 20 s of
# libFuzzer each; a crash, sanitizer report or slow input fails CI (docs/RELIABILITY.md).
CI=true JOBS="$(nproc)" sh tests/fuzz/run.sh
