#!/bin/sh
# The radiosity solve's share of a hybrid frame (issue 11, goal 4), measured two ways in
# interleaved rounds on the local farm:
#   - from the master's log: the solve's wall time (preparation, head start and rounds, as the
#     master's "radiosity solve ... merged in X s" line says) over the job's wall time (from
#     "submitted" to "DONE");
#   - by difference: the auto frame's whole-process wall time against the same frame rendered
#     with `--integrator distributed` (the same direct light, no radiosity).
#
# Usage, from the repository root:
#   tests/bench/solve_share.sh BUILD_DIR [ROUNDS] [SPP] [RES...]
# e.g. tests/bench/solve_share.sh build 5 4 128 256
# Environment: SS_SCENE (default scenes/cornell-box/cornell_box.txtpb), SS_THREADS (default 2),
# SS_EXTRA adds flags to every render, SS_OUT (default /tmp/tessera-solve-share).
set -eu
build=${1:?usage: solve_share.sh BUILD_DIR [ROUNDS] [SPP] [RES...]}
rounds=${2:-5}
spp=${3:-4}
shift
[ $# -gt 0 ] && shift
[ $# -gt 0 ] && shift
resolutions=${*:-128 256}
tessera="$build/node/tessera"
scene=${SS_SCENE:-scenes/cornell-box/cornell_box.txtpb}
threads=${SS_THREADS:-2}
extra=${SS_EXTRA:-}
out=${SS_OUT:-/tmp/tessera-solve-share}
[ -x "$tessera" ] || { echo "solve_share.sh: no $tessera (build it first)" >&2; exit 2; }
[ -f "$scene" ] || { echo "solve_share.sh: no scene $scene (run from the repository root, or set SS_SCENE)" >&2; exit 2; }
for n in "$rounds" "$spp"; do
  case "$n" in '' | *[!0-9]* | 0) echo "solve_share.sh: ROUNDS and SPP must be positive integers, not '$n'" >&2; exit 2 ;; esac
done
mkdir -p "$out"
csv="$out/shares.csv"
echo "round,res,auto_wall,distributed_wall,solve_s,job_s" >"$csv"

seconds() {  # seconds 'YYYY-MM-DD HH:MM:SS.mmm': seconds since midnight
  echo "$1" | awk '{ split($2, t, ":"); print t[1] * 3600 + t[2] * 60 + t[3] }'
}

round=1
while [ "$round" -le "$rounds" ]; do
  for res in $resolutions; do
    log="$out/auto_${res}.log"
    # shellcheck disable=SC2086
    /usr/bin/time -f "SS_TIME %e" -o "$log.time" "$tessera" render "$scene" -o "$out/auto_$res.exr" \
      --integrator auto --spp "$spp" --res "${res}x$res" --threads "$threads" $extra >"$log" 2>&1 ||
      { echo "solve_share.sh: the auto render failed (log: $log)" >&2; exit 1; }
    auto_wall=$(awk '/^SS_TIME/ {print $2}' "$log.time")
    # shellcheck disable=SC2086
    /usr/bin/time -f "SS_TIME %e" -o "$out/dist.time" "$tessera" render "$scene" -o "$out/dist_$res.exr" \
      --integrator distributed --spp "$spp" --res "${res}x$res" --threads "$threads" --quiet $extra \
      >"$out/dist.log" 2>&1 || { echo "solve_share.sh: the distributed render failed (log: $out/dist.log)" >&2; exit 1; }
    dist_wall=$(awk '/^SS_TIME/ {print $2}' "$out/dist.time")
    solve=$(sed -n 's/.*radiosity solve [0-9]*: .* merged in \([0-9.]*\) s of wall time.*/\1/p' "$log" | head -1)
    submitted=$(sed -n 's/^\[\([^]]*\)\].*job j-[0-9]* submitted.*/\1/p' "$log" | head -1)
    done_at=$(sed -n "s/^\[\([^]]*\)\].* DONE .*/\1/p" "$log" | head -1)
    job=0
    if [ -n "$submitted" ] && [ -n "$done_at" ]; then
      job=$(awk -v a="$(seconds "$submitted")" -v b="$(seconds "$done_at")" 'BEGIN { printf "%.3f", b - a }')
    fi
    echo "$round,$res,$auto_wall,$dist_wall,${solve:-0},$job" >>"$csv"
  done
  echo "round $round of $rounds done ($(uptime | sed 's/.*load/load/'))" >&2
  round=$((round + 1))
done

awk -F, 'NR > 1 {
  res = $2; k = ++n[res]
  if (!(res in seen)) { seen[res] = 1; list[++nRes] = res }
  aw[res, k] = $3; dw[res, k] = $4; sv[res, k] = $5; jb[res, k] = $6
  bylog[res, k] = ($6 > 0) ? $5 / $6 : 0
  bydiff[res, k] = ($3 > 0) ? ($3 - $4) / $3 : 0
}
function median(src, res, k,   i, j, t, a) {
  for (i = 1; i <= k; i++) a[i] = src[res, i]
  for (i = 2; i <= k; i++) for (j = i; j > 1 && a[j - 1] > a[j]; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
  return (k % 2) ? a[(k + 1) / 2] : (a[k / 2] + a[k / 2 + 1]) / 2
}
END {
  printf "medians over %d rounds:\n", n[list[1]]
  printf "%4s %10s %10s %10s %10s %12s %13s\n", "res", "auto s", "distrib s", "solve s", "job s", "solve/job", "(auto-dist)/auto"
  for (q = 1; q <= nRes; q++) {
    r = list[q]; k = n[r]
    printf "%4s %10.3f %10.3f %10.3f %10.3f %12.2f %13.2f\n", r, median(aw, r, k), median(dw, r, k), median(sv, r, k), median(jb, r, k), median(bylog, r, k), median(bydiff, r, k)
  }
}' "$csv" | tee "$out/summary.txt"
