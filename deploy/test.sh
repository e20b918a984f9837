#!/bin/sh
# Installs everything, builds, and runs every test (CI runs exactly this).
set -eu
cd "$(dirname "$0")/.."
sh deploy/install-deps.sh
sh deploy/build.sh
ctest --test-dir build --output-on-failure -j 2 --timeout 900
