#!/bin/sh
# Wall time to a given accuracy, Tessera against Blender Cycles, measured in one run.
#
# Usage, from the repository root:
#   tests/bench/time_to_error.sh BUILD_DIR [OUT_DIR] [RES...]
# e.g. tests/bench/time_to_error.sh build /tmp/tte 128 256
#
# For each resolution (default 128 and 256): a Tessera spp ladder per integrator (`path`, `auto`)
# and Cycles (../shared/peers/cycles/cycles_render.py, needs `apt-get install blender` on the
# measuring machine only) at two sample counts, all rendering the shared Cornell box with 2
# threads. Every point is a whole process timed by wall clock (Tessera: scene load, radiosity,
# the local farm, EXR write; Cycles: Blender's start-up included). Error: relative MSE against the
# shared 128 x 128 Cycles reference with the light panel left out (`tessera compare
# --exclude-above 1.5`); a 256 x 256 image is box-averaged to 128 x 128 first (each reference
# pixel is the mean over its square, so this is exact, and it takes 4 of the image's pixels).
# Then each one's time (wall, and CPU: user + system of the process) to relMSE 1e-3 and 3e-4 by log-log interpolation between the two
# ladder points around the target (extrapolated from the last two, marked '~', when none is
# below it), and Cycles' time over Tessera's.
#
# Ladders: at 128 x 128 Cycles 64 256, path 16 64 256, auto 1 4 16; at 256 x 256 (four pixels per
# reference pixel, so a quarter of the samples reach the same error) Cycles 16 64, path 4 16 64,
# auto 1 4. Environment: TTE_PATH_SPP, TTE_AUTO_SPP, TTE_CYCLES_SPP override them for every
# resolution (space-separated), TTE_EXTRA='--in-process' adds flags to every Tessera render,
# TTE_THREADS (default 2), TTE_SUMMARY_ONLY=1 only summarises OUT_DIR/points.csv again.
# Other scenes: TTE_SCENE=ROOM.txtpb measures a Tessera scene whose OBJ (TTE_OBJ, default the
# scene's path with .obj) Cycles renders, with the camera flags of the scene's "# Cycles: ..."
# comment line (scenes/rooms/ has them); TTE_REF is then the converged Cycles reference and
# TTE_REF_RES its (square) resolution, to which every image is box-averaged before the comparison
# (scenes/rooms/reference/ holds 64 x 64 ones: TTE_REF_RES=64).
# Last, each renderer's throughput: samples per second between its last two ladder points.
set -eu
build=${1:?usage: time_to_error.sh BUILD_DIR [OUT_DIR] [RES...]}
out=${2:-/tmp/tessera-time-to-error}
shift
[ $# -gt 0 ] && shift
resolutions=${*:-128 256}
tessera="$build/node/tessera"
shared=${SHARED_DIR:-../shared}
[ -d "$shared/scenes" ] || { echo "time_to_error.sh: no $shared/scenes (run from the repository root, or set SHARED_DIR)" >&2; exit 2; }
scene=${TTE_SCENE:-scenes/cornell-box/cornell_box.txtpb}
ref_res=${TTE_REF_RES:-128}
cycles_args=
if [ -n "${TTE_SCENE:-}" ]; then
  [ -f "$scene" ] || { echo "time_to_error.sh: TTE_SCENE: no file $scene" >&2; exit 2; }
  obj=${TTE_OBJ:-${scene%.txtpb}.obj}
  ref=${TTE_REF:?time_to_error.sh: TTE_SCENE needs TTE_REF, the converged Cycles reference}
  cycles_args=$(sed -n 's/^# Cycles: //p' "$scene" | head -1)
else
  obj="$shared/scenes/cornell-box/cornell_box.obj"
  ref="$shared/scenes/cornell-box/reference/cycles_ref_128.exr"
fi
for f in "$obj" "$ref"; do
  [ -f "$f" ] || { echo "time_to_error.sh: no file $f" >&2; exit 2; }
done
case "$ref_res" in '' | *[!0-9]*) echo "time_to_error.sh: TTE_REF_RES must be a positive integer, not '$ref_res'" >&2; exit 2 ;; esac
cycles_py="$shared/peers/cycles/cycles_render.py"
threads=${TTE_THREADS:-2}
extra=${TTE_EXTRA:-}
mkdir -p "$out"
results="$out/points.csv"

# ladder KIND RES: the sample counts of one renderer at one resolution.
ladder() {
  case "$1" in
    cycles) override=${TTE_CYCLES_SPP:-}; low="64 256"; high="16 64" ;;
    path) override=${TTE_PATH_SPP:-}; low="16 64 256"; high="4 16 64" ;;
    auto) override=${TTE_AUTO_SPP:-}; low="1 4 16"; high="1 4" ;;
  esac
  if [ -n "$override" ]; then echo "$override"; elif [ "$2" -le 128 ]; then echo "$low"; else echo "$high"; fi
}

# timed LOG CMD...: runs CMD with output to LOG; sets $wall and $cpu (user + system seconds).
timed() {
  log=$1
  shift
  /usr/bin/time -f "TTE_TIME %e %U %S" -o "$log.time" "$@" >"$log" 2>&1
  wall=$(awk '/^TTE_TIME/ {print $2}' "$log.time")
  cpu=$(awk '/^TTE_TIME/ {print $3 + $4}' "$log.time")
}

# relmse IMAGE RES: the image's relative MSE against the 128 x 128 reference.
relmse() {
  img=$1
  if [ "$2" != "$ref_res" ]; then
    oiiotool "$img" --resize:filter=box "${ref_res}x$ref_res" -o "$img.$ref_res.exr"
    img="$img.$ref_res.exr"
  fi
  "$tessera" compare "$img" "$ref" --exclude-above 1.5 | awk '/^relmse/ {print $2}'
}

point() {  # point RES NAME SPP IMAGE (after timed)
  e=$(relmse "$4" "$1")
  echo "$1,$2,$3,$wall,$cpu,$e" >>"$results"
  printf '%4s %-8s %5s spp  wall %7.2f s  cpu %7.2f s  relMSE %s\n' "$1" "$2" "$3" "$wall" "$cpu" "$e"
}

[ "${TTE_SUMMARY_ONLY:-0}" = 1 ] || echo "res,renderer,spp,wall_s,cpu_s,relmse" >"$results"
[ "${TTE_SUMMARY_ONLY:-0}" = 1 ] && resolutions=
for res in $resolutions; do
  for spp in $(ladder cycles "$res"); do
    img="$out/cycles_${res}_$spp.exr"
    # shellcheck disable=SC2086
    timed "$out/cycles_${res}_$spp.log" blender -b --factory-startup -noaudio --python \
      "$cycles_py" -- --obj "$obj" --res "$res" --spp "$spp" --threads "$threads" --seed 0 \
      --out "$img" $cycles_args
    point "$res" cycles "$spp" "$img"
  done
  for integrator in path auto; do
    for spp in $(ladder "$integrator" "$res"); do
      img="$out/${integrator}_${res}_$spp.exr"
      # shellcheck disable=SC2086
      timed "$out/${integrator}_${res}_$spp.log" "$tessera" render "$scene" -o "$img" \
        --integrator "$integrator" --spp "$spp" --res "${res}x$res" --threads "$threads" \
        --quiet $extra
      point "$res" "$integrator" "$spp" "$img"
    done
  done
done

# Time to each target by log-log interpolation, and the ratios to Cycles.
echo
for column in wall cpu; do
echo "time = $column seconds:"
awk -F, -v col="$column" 'NR > 1 {
  key = $1 SUBSEP $2; n[key]++; t[key, n[key]] = (col == "cpu" ? $5 : $4); e[key, n[key]] = $6
  if (!(($1) in seenRes)) { seenRes[$1] = 1; resList[++nRes] = $1 }
  if (!(($2) in seenName)) { seenName[$2] = 1; nameList[++nName] = $2 }
}
function timeTo(key, target,   i, k, a, b) {
  k = n[key]
  if (k < 2) return ""
  for (i = 1; i < k; i++)
    if (e[key, i] >= target && e[key, i + 1] <= target) { a = i; b = i + 1; break }
  mark = ""
  if (a == "") {
    if (e[key, 1] <= target) { a = 1; b = 2 } else { a = k - 1; b = k }
    mark = "~"
  }
  if (e[key, a] == e[key, b]) return ""
  s = (log(t[key, b]) - log(t[key, a])) / (log(e[key, b]) - log(e[key, a]))
  return mark sprintf("%.2f", exp(log(t[key, a]) + s * (log(target) - log(e[key, a]))))
}
function num(x) { sub(/^~/, "", x); return x + 0 }
END {
  printf "%4s %-8s %12s %12s %10s %10s\n", "res", "renderer", "t(1e-3) s", "t(3e-4) s", "Cy/T 1e-3", "Cy/T 3e-4"
  for (r = 1; r <= nRes; r++) {
    res = resList[r]
    c1 = timeTo(res SUBSEP "cycles", 1e-3); c3 = timeTo(res SUBSEP "cycles", 3e-4)
    for (m = 1; m <= nName; m++) {
      name = nameList[m]; key = res SUBSEP name
      if (!(key in n)) continue
      a1 = timeTo(key, 1e-3); a3 = timeTo(key, 3e-4)
      r1 = (a1 != "" && c1 != "") ? sprintf("%.2f", num(c1) / num(a1)) : "-"
      r3 = (a3 != "" && c3 != "") ? sprintf("%.2f", num(c3) / num(a3)) : "-"
      printf "%4s %-8s %12s %12s %10s %10s\n", res, name, a1, a3, r1, r3
    }
  }
  print "(~: extrapolated beyond the ladder; Cy/T: Cycles time over this renderer'"'"'s, > 1 is faster)"
}' "$results"
done | tee "$out/summary.txt"

# Throughput: samples per second from the last two ladder points of each renderer (the slope,
# so that start-up and other fixed costs drop out of both), and Tessera's over Cycles'.
awk -F, 'NR > 1 {
  key = $1 SUBSEP $2; n[key]++; s[key, n[key]] = $3; w[key, n[key]] = $4; c[key, n[key]] = $5
  if (!(($1) in seenRes)) { seenRes[$1] = 1; resList[++nRes] = $1 }
  if (!(($2) in seenName)) { seenName[$2] = 1; nameList[++nName] = $2 }
}
function rate(key, res, t,   k, dt) {
  k = n[key]
  if (k < 2) return 0
  dt = t[key, k] - t[key, k - 1]
  return dt > 0 ? (s[key, k] - s[key, k - 1]) * res * res / dt : 0
}
END {
  print ""
  print "throughput (samples/s between the last two ladder points):"
  printf "%4s %-8s %14s %14s %12s %12s\n", "res", "renderer", "wall samp/s", "cpu samp/s", "T/Cy wall", "T/Cy cpu"
  for (r = 1; r <= nRes; r++) {
    res = resList[r]
    cw = rate(res SUBSEP "cycles", res, w); cc = rate(res SUBSEP "cycles", res, c)
    for (m = 1; m <= nName; m++) {
      key = res SUBSEP nameList[m]
      if (!(key in n)) continue
      tw = rate(key, res, w); tc = rate(key, res, c)
      printf "%4s %-8s %14.0f %14.0f %12s %12s\n", res, nameList[m], tw, tc,
        (cw > 0 && tw > 0) ? sprintf("%.2f", tw / cw) : "-", (cc > 0 && tc > 0) ? sprintf("%.2f", tc / cc) : "-"
    }
  }
  print "(auto switches integrator with the sample count, so its slope is not one integrator'"'"'s rate)"
}' "$results" | tee -a "$out/summary.txt"
