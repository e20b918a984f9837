#!/bin/sh
# Local-farm overhead against --in-process: whole-process wall time of one frame rendered both
# ways by each binary given, interleaved in one loop (binary, then mode, then the next), and the
# median of the runs per binary and mode.
#
# Usage, from the repository root:
#   sh tests/bench/local_farm_overhead.sh RUNS SCENE "RENDER FLAGS" TESSERA...
# e.g. the small frame (about a minute for two binaries and five runs):
#   sh tests/bench/local_farm_overhead.sh 5 scenes/motion-blur.txtpb "--frame 0 --threads 2" \
#     /tmp/tessera-before build/node/tessera
# and a frame over 5 s (the Cornell box at 256 x 256, 64 spp, path):
#   sh tests/bench/local_farm_overhead.sh 5 scenes/cornell-box/cornell_box.txtpb \
#     "--res 256x256 --spp 64 --integrator path --threads 2" /tmp/tessera-before build/node/tessera
set -eu
runs=$1
scene=$2
flags=$3
shift 3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

i=0
while [ "$i" -lt "$runs" ]; do
  b=0
  for tessera in "$@"; do
    for mode in farm in-process; do
      extra=""
      [ "$mode" = in-process ] && extra="--in-process"
      # shellcheck disable=SC2086  # the flags are split on purpose
      /usr/bin/time -f %e -a -o "$tmp/$b-$mode" "$tessera" render "$scene" -o "$tmp/out.exr" \
        $flags --quiet $extra
    done
    b=$((b + 1))
  done
  i=$((i + 1))
done

median() { sort -n "$1" | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
echo "runs per cell: $runs; load average now: $(cut -d" " -f1-3 /proc/loadavg)"
printf '%-40s %10s %12s %10s %8s\n' binary farm_s in_process_s overhead_s ratio
b=0
for tessera in "$@"; do
  farm=$(median "$tmp/$b-farm")
  local=$(median "$tmp/$b-in-process")
  printf '%-40s %10s %12s %10s %8s\n' "$tessera" "$farm" "$local" \
    "$(echo "$farm $local" | awk '{printf "%.2f", $1 - $2}')" \
    "$(echo "$farm $local" | awk '{printf "%.3f", $1 / $2}')"
  echo "  runs, farm: $(tr '\n' ' ' <"$tmp/$b-farm")  in-process: $(tr '\n' ' ' <"$tmp/$b-in-process")"
  b=$((b + 1))
done
