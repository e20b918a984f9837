#!/bin/sh
# Builds the libFuzzer targets with clang (address and undefined-behaviour sanitizers) in
# build-fuzz/ and runs each one, starting from its seed corpus.
#   tests/fuzz/run.sh              long mode: 600 s per target
#   CI=true tests/fuzz/run.sh      CI's short mode: 20 s per target (deploy/test.sh runs it)
#   FUZZ_SECONDS=N tests/fuzz/run.sh   N s per target
#   tests/fuzz/run.sh TARGET...    only these targets
# Inputs that add coverage go to build-fuzz/corpus/TARGET (the seeds in the repository are left
# alone); a crash leaves build-fuzz/TARGET-crash-* and a non-zero exit. Without clang it says so
# and exits 0: every build's ctest still replays the corpus (fuzz_replay_*).
set -eu
cd "$(dirname "$0")/../.."
if ! command -v clang++ >/dev/null 2>&1; then
  echo "tests/fuzz/run.sh: clang++ not found (deploy/install-deps.sh installs it); not fuzzing"
  exit 0
fi
if [ "${CI:-}" = true ]; then default_seconds=20; else default_seconds=600; fi
seconds=${FUZZ_SECONDS:-$default_seconds}
# An input slower than this is a finding; the short mode allows for a loaded CI machine.
if [ "$seconds" -le 60 ]; then per_input=120; else per_input=30; fi
targets=${*:-"fuzz_scene_text fuzz_obj_mtl fuzz_exr_tile fuzz_farm_requests"}
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
# -O1 and line tables only: sanitizer reports keep file:line stacks, and each file compiles in
# about 11 % less CPU than at -O2 -g (the build is most of a short run's cost; docs/RELIABILITY.md).
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_CXX_COMPILER=clang++ -DTESSERA_FUZZ=ON \
  -DCMAKE_CXX_FLAGS="$sanitize -fsanitize=fuzzer-no-link" \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only -DNDEBUG" >/dev/null
# shellcheck disable=SC2086
cmake --build build-fuzz -j "${JOBS:-2}" --target $targets
status=0
for target in $targets; do
  mkdir -p "build-fuzz/corpus/$target"
  echo "== $target: $seconds s"
  # Leaks in gRPC's and OpenEXR's process-wide state are not findings; crashes and UB are.
  if ! ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=print_stacktrace=1 \
    "build-fuzz/tests/fuzz/$target" -max_total_time="$seconds" -timeout="$per_input" -rss_limit_mb=4096 \
    -artifact_prefix="build-fuzz/$target-" -print_final_stats=1 \
    "build-fuzz/corpus/$target" "tests/fuzz/corpus/$target" >"build-fuzz/$target.log" 2>&1; then
    echo "$target: FAILED, see build-fuzz/$target.log and build-fuzz/$target-crash-*"
    tail -40 "build-fuzz/$target.log"
    status=1
  else
    grep -E "^stat::number_of_executed_units|^stat::new_units_added|^#[0-9]+ +DONE" \
      "build-fuzz/$target.log" | tail -3
  fi
done
exit $status
