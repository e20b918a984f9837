#!/bin/sh
# Radiosity solved as farm tasks on the local farm: solve wall time with 1 and 2 workers of one
# thread each on the Cornell box (its default mesh, and about 1k, 4k and 16k patches with a
# 64 x 64 hemicube), and the bytes the master and workers move per round. The numbers come from the master's log
# line at the end of each solve ("... rounds merged in S s of wall time; moved ...").
# Usage: sh tests/bench/radiosity_farm.sh [build-dir]   (about 10 minutes on 2 cores)
set -eu
build=${1:-build}
tessera=$(realpath "$build/node/tessera")
src=$(pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# scene-file label: prints one line per worker count.
solve() {
  scene=$1
  label=$2
  for workers in 1 2; do
    log="$tmp/$label-$workers.log"
    # A tiny image: the time is the solve's (tiles wait for it and take milliseconds).
    /usr/bin/time -f "cpu_s=%U+%S" "$tessera" render "$scene" -o "$tmp/$label-$workers.exr" \
      --integrator radiosity --res 16x16 --spp 1 --workers "$workers" --threads "$workers" \
      >"$log" 2>&1
    line=$(grep "rounds merged in" "$log" | tail -1)
    patches=$(grep -o "([0-9]* patches)" "$log" | tail -1 | tr -dc 0-9)
    seconds=$(echo "$line" | sed -n 's/.* in \([0-9.]*\) s of wall time.*/\1/p')
    rounds=$(echo "$line" | sed -n 's/.*: \([0-9]*\) rounds merged.*/\1/p')
    merging=$(echo "$line" | sed -n 's/.*(\([0-9.]*\) s of it merging.*/\1/p')
    perRound=$(echo "$line" | sed -n 's/.*(\([0-9]*\) B per round.*/\1/p')
    cpu=$(grep -o "cpu_s=[0-9.+]*" "$log" | tail -1)
    echo "$label workers=$workers patches=$patches rounds=$rounds solve_s=$seconds merge_s=$merging bytes_per_round=$perRound process_$cpu"
  done
}

# The Cornell box with patches of the given size (scene units; the box is 556 wide) and a
# 64 x 64 hemicube, written beside the original so that its OBJ is found.
cornell() {
  scene="$tmp/cornell-box/patch-$1.txtpb"
  sed "s/^render {/render {\n  radiosity { patch_size: $1 hemicube_resolution: 64 }/" \
    "$tmp/cornell-box/cornell_box.txtpb" >"$scene"
  echo "$scene"
}
cp -r "$src/scenes/cornell-box" "$tmp/cornell-box"

solve "$tmp/cornell-box/cornell_box.txtpb" cornell-box-default
solve "$(cornell 120)" cornell-1k
solve "$(cornell 60)" cornell-4k
solve "$(cornell 30)" cornell-16k
