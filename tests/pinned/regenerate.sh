#!/bin/sh
# Rewrites tests/pinned/pinned_digests.txt from the current build's renders.
# Usage: tests/pinned/regenerate.sh [BUILD_DIR]   (default: build)
set -eu
build=${1:-build}
cmake --build "$build" --target test_pinned tessera
TESSERA_REGENERATE_PINS=1 "$build/tests/test_pinned" --gtest_filter='PinnedImageList.*'
git diff --stat -- tests/pinned/pinned_digests.txt || true
