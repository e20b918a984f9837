#!/bin/sh
# Path-tracing throughput, Tessera against Blender Cycles: samples per second on the same scene,
# threads and resolution, in interleaved rounds so that the shared machine's drift hits both.
#
# Usage, from the repository root:
#   tests/bench/path_throughput.sh BUILD_DIR [ROUNDS] [RES...]
# e.g. tests/bench/path_throughput.sh build 5 128 256
#
# Each round renders, per resolution, Cycles (../shared/peers/cycles/cycles_render.py; needs
# `apt-get install blender` on the measuring machine only) and `tessera render --integrator path`
# at a low and a high sample count (default 64 and 256 at 128 x 128, 16 and 64 above), every one
# a whole process. A renderer's rate in a round is the samples it added between the two counts
# over the time they took (the slope, so that start-up, scene load and EXR writing drop out).
# Printed: every round's rates and the Tessera / Cycles ratio, then the median ratio over the
# rounds, by wall time, by CPU time (user + system) and, for Cycles, also by the render call's
# own time that the Cycles script records (Blender's start-up left out entirely).
#
# Environment: PT_SPP="LOW HIGH" sets the sample counts for every resolution, PT_THREADS
# (default 2), PT_EXTRA adds flags to every Tessera render (e.g. '--in-process'), PT_BASELINE=PATH
# adds a second Tessera binary (say, main's) measured in the same rounds, PT_OUT (default
# /tmp/tessera-path-throughput) keeps the images, logs and rates.csv.
set -eu
build=${1:?usage: path_throughput.sh BUILD_DIR [ROUNDS] [RES...]}
rounds=${2:-5}
shift
[ $# -gt 0 ] && shift
resolutions=${*:-128 256}
tessera="$build/node/tessera"
shared=${SHARED_DIR:-../shared}
[ -d "$shared/scenes" ] || { echo "path_throughput.sh: no $shared/scenes (run from the repository root, or set SHARED_DIR)" >&2; exit 2; }
[ -x "$tessera" ] || { echo "path_throughput.sh: no $tessera (build it first)" >&2; exit 2; }
command -v blender >/dev/null || { echo "path_throughput.sh: no blender on PATH (apt-get install blender, on the measuring machine only)" >&2; exit 2; }
case "$rounds" in '' | *[!0-9]*) echo "path_throughput.sh: ROUNDS must be a positive integer, not '$rounds'" >&2; exit 2 ;; esac
[ "$rounds" -ge 1 ] || { echo "path_throughput.sh: ROUNDS must be at least 1" >&2; exit 2; }
cornell=scenes/cornell-box/cornell_box.txtpb
obj="$shared/scenes/cornell-box/cornell_box.obj"
cycles_py="$shared/peers/cycles/cycles_render.py"
threads=${PT_THREADS:-2}
extra=${PT_EXTRA:-}
baseline=${PT_BASELINE:-}
out=${PT_OUT:-/tmp/tessera-path-throughput}
mkdir -p "$out"
csv="$out/rates.csv"
echo "round,res,renderer,low_spp,high_spp,wall_rate,cpu_rate,call_rate" >"$csv"

counts() {  # counts RES: the low and high sample counts
  if [ -n "${PT_SPP:-}" ]; then echo "$PT_SPP"; elif [ "$1" -le 128 ]; then echo "64 256"; else echo "16 64"; fi
}

# timed LOG CMD...: runs CMD; sets $wall and $cpu (user + system seconds).
timed() {
  log=$1
  shift
  /usr/bin/time -f "PT_TIME %e %U %S" -o "$log.time" "$@" >"$log" 2>&1 ||
    { echo "path_throughput.sh: failed: $* (log: $log)" >&2; exit 1; }
  wall=$(awk '/^PT_TIME/ {print $2}' "$log.time")
  cpu=$(awk '/^PT_TIME/ {print $3 + $4}' "$log.time")
}

cycles_call() {  # cycles_call IMAGE: the render call's seconds from the script's JSON
  /usr/bin/python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["render_call_s"])' "$1.json"
}

# render NAME RES SPP: one whole process; sets $wall, $cpu and $call (0 for Tessera).
render() {
  img="$out/$1_$2_$3.exr"
  case "$1" in
    cycles)
      timed "$out/$1_$2_$3.log" blender -b --factory-startup -noaudio --python "$cycles_py" -- \
        --obj "$obj" --res "$2" --spp "$3" --threads "$threads" --seed 0 --out "$img"
      call=$(cycles_call "$img") ;;
    tessera | baseline)
      bin=$tessera
      [ "$1" = baseline ] && bin=$baseline
      # shellcheck disable=SC2086
      timed "$out/$1_$2_$3.log" "$bin" render "$cornell" -o "$img" --integrator path \
        --spp "$3" --res "$2x$2" --threads "$threads" --quiet $extra
      call=0 ;;
  esac
}

renderers="cycles tessera"
[ -n "$baseline" ] && renderers="$renderers baseline"
round=1
while [ "$round" -le "$rounds" ]; do
  for res in $resolutions; do
    set -- $(counts "$res")
    low=$1 high=$2
    for name in $renderers; do
      render "$name" "$res" "$low"
      w0=$wall c0=$cpu k0=$call
      render "$name" "$res" "$high"
      awk -v r="$round" -v res="$res" -v n="$name" -v lo="$low" -v hi="$high" \
        -v w0="$w0" -v w1="$wall" -v c0="$c0" -v c1="$cpu" -v k0="$k0" -v k1="$call" 'BEGIN {
        s = (hi - lo) * res * res
        wr = (w1 > w0) ? s / (w1 - w0) : 0; cr = (c1 > c0) ? s / (c1 - c0) : 0
        kr = (k1 > k0) ? s / (k1 - k0) : 0
        printf "%d,%d,%s,%d,%d,%.0f,%.0f,%.0f\n", r, res, n, lo, hi, wr, cr, kr }' >>"$csv"
    done
  done
  echo "round $round of $rounds done ($(uptime | sed 's/.*load/load/'))" >&2
  round=$((round + 1))
done

awk -F, 'NR > 1 {
  key = $1 SUBSEP $2
  wall[key, $3] = $6; cpu[key, $3] = $7; call[key, $3] = $8
  if (!($1 in seenRound)) { seenRound[$1] = 1; roundList[++nRounds] = $1 }
  if (!($2 in seenRes)) { seenRes[$2] = 1; resList[++nRes] = $2 }
  if (!($3 in seenName)) { seenName[$3] = 1; if ($3 != "cycles") nameList[++nNames] = $3 }
}
function median(a, k,   i, j, t) {
  for (i = 2; i <= k; i++) for (j = i; j > 1 && a[j - 1] > a[j]; j--) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
  return (k % 2) ? a[(k + 1) / 2] : (a[k / 2] + a[k / 2 + 1]) / 2
}
function ratio(x, y) { return (x > 0 && y > 0) ? x / y : 0 }
function show(a, k) { return k > 0 ? sprintf("%.2f", median(a, k)) : "-" }
END {
  printf "%5s %4s %-9s %13s %13s %13s %9s %9s %9s\n", "round", "res", "renderer", "wall samp/s", "cpu samp/s", "Cy call", "/Cy wall", "/Cy cpu", "/Cy call"
  for (r = 1; r <= nRounds; r++) for (q = 1; q <= nRes; q++) {
    key = roundList[r] SUBSEP resList[q]
    printf "%5s %4s %-9s %13.0f %13.0f %13.0f\n", roundList[r], resList[q], "cycles", wall[key, "cycles"], cpu[key, "cycles"], call[key, "cycles"]
    for (m = 1; m <= nNames; m++) {
      n = nameList[m]
      printf "%5s %4s %-9s %13.0f %13.0f %13s %9.2f %9.2f %9.2f\n", roundList[r], resList[q], n, wall[key, n], cpu[key, n], "", ratio(wall[key, n], wall[key, "cycles"]), ratio(cpu[key, n], cpu[key, "cycles"]), ratio(wall[key, n], call[key, "cycles"])
    }
  }
  print ""
  print "median over the rounds of Tessera / Cycles (samples per second; > 1: Tessera is faster):"
  printf "%4s %-9s %9s %9s %9s\n", "res", "renderer", "wall", "cpu", "vs call"
  for (q = 1; q <= nRes; q++) for (m = 1; m <= nNames; m++) {
    n = nameList[m]
    # Rounds where a time did not grow between the two counts (too few samples) give no ratio.
    ka = kb = kc = 0
    for (r = 1; r <= nRounds; r++) {
      key = roundList[r] SUBSEP resList[q]
      x = ratio(wall[key, n], wall[key, "cycles"]); if (x > 0) a[++ka] = x
      x = ratio(cpu[key, n], cpu[key, "cycles"]); if (x > 0) b[++kb] = x
      x = ratio(wall[key, n], call[key, "cycles"]); if (x > 0) c[++kc] = x
    }
    printf "%4s %-9s %9s %9s %9s\n", resList[q], n, show(a, ka), show(b, kb), show(c, kc)
  }
  print "(vs call: Tessera'"'"'s wall rate over the rate of Cycles'"'"' render call alone)"
}' "$csv" | tee "$out/summary.txt"
