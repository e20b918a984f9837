#!/bin/sh
# Reproduces the tradeoff ladders of docs/ACCURACY.md (the measurements the quality presets were
# chosen from). Usage, from the repository root: tests/bench/tradeoff_presets.sh BUILD_DIR [OUT_DIR]
# Each ladder point renders in its own process. The fronts rank by CPU seconds (--time cpu): on
# a shared machine wall time mostly measures the other users. Images go to OUT_DIR; the CSV,
# plot, summary and gnuplot script of each ladder are copied to docs/accuracy/NAME/.
set -eu
build=${1:?usage: tradeoff_presets.sh BUILD_DIR [OUT_DIR]}
out=${2:-/tmp/tessera-accuracy}
tessera="$build/node/tessera"
cornell=scenes/cornell-box/cornell_box.txtpb
cycles=${SHARED_DIR:-../shared}/scenes/cornell-box/reference/cycles_ref_128.exr

# 1. Cornell box, 128x128, against Cycles: integrator x samples.
"$tessera" tradeoff "$cornell" -o "$out/cornell-integrator-spp" --res 128x128 --threads 2 \
  --time cpu --reference "$cycles" --exclude-above 1.5 \
  --knob integrator=path,hybrid --knob spp=4,16,64,256
# 2. Cornell box, path integrator at 64 spp: ray depth.
"$tessera" tradeoff "$cornell" -o "$out/cornell-depth" --res 128x128 --threads 2 \
  --time cpu --reference "$cycles" --exclude-above 1.5 --integrator path --spp 64 \
  --knob max-depth=2,3,5,8,64
# 3. Cornell box, hybrid at 16 spp: radiosity hemicube resolution x shooting threshold.
"$tessera" tradeoff "$cornell" -o "$out/cornell-radiosity" --res 128x128 --threads 2 \
  --time cpu --reference "$cycles" --exclude-above 1.5 --integrator hybrid --spp 16 \
  --knob hemicube-resolution=32,64,128 --knob shooting-threshold=0.05,0.01,0.002
# 5. Cornell box, hybrid with a cheap radiosity solve: hemicube resolution x samples.
"$tessera" tradeoff "$cornell" -o "$out/cornell-hybrid-cheap" --res 128x128 --threads 2 \
  --time cpu --reference "$cycles" --exclude-above 1.5 --integrator hybrid \
  --knob hemicube-resolution=16,32 --knob spp=4,16,64
# 4. Distributed effects (gloss, translucency, soft shadow), 160x120, against a path-traced
#    reference (1024 spp, its own seed): integrator x samples x light zones.
"$tessera" tradeoff scenes/distributed-effects.txtpb -o "$out/effects-spp-zones" --res 160x120 \
  --threads 2 --time cpu --reference-spp 1024 \
  --knob integrator=distributed,path --knob spp=4,16,64,256 --knob light-zones=1,16
# 6. Adaptive subdivision on both scenes (the effects ladder reuses the reference of ladder 4).
"$tessera" tradeoff "$cornell" -o "$out/cornell-adaptive" --res 128x128 --threads 2 \
  --time cpu --reference "$cycles" --exclude-above 1.5 --integrator path \
  --knob adaptive-threshold=0,0.05,0.2 --knob spp=4,16,64
"$tessera" tradeoff scenes/distributed-effects.txtpb -o "$out/effects-adaptive" --res 160x120 \
  --threads 2 --time cpu --reference "$out/effects-spp-zones/reference.exr" \
  --knob adaptive-threshold=0,0.05,0.2 --knob spp=4,16,64
# 7. The presets themselves, as a knob (Cornell: with either integrator).
"$tessera" tradeoff "$cornell" -o "$out/cornell-presets" --res 128x128 --threads 2 \
  --time cpu --reference "$cycles" --exclude-above 1.5 \
  --knob quality=draft,preview,final --knob integrator=path,hybrid
"$tessera" tradeoff scenes/distributed-effects.txtpb -o "$out/effects-presets" --res 160x120 \
  --threads 2 --time cpu --reference "$out/effects-spp-zones/reference.exr" \
  --knob quality=draft,preview,final

for ladder in cornell-integrator-spp cornell-depth cornell-radiosity cornell-hybrid-cheap \
  effects-spp-zones cornell-adaptive effects-adaptive cornell-presets effects-presets; do
  mkdir -p "docs/accuracy/$ladder"
  for f in tradeoff.csv tradeoff.png summary.txt tradeoff.gp; do
    if [ -f "$out/$ladder/$f" ]; then cp "$out/$ladder/$f" "docs/accuracy/$ladder/"; fi
  done
done

# The tables at the end of docs/ACCURACY.md, from the CSV files just copied.
/usr/bin/python3 tests/bench/accuracy_tables.py \
  "They are from the run of $(date -u '+%Y-%m-%d %H:%M') UTC, tessera at $(git rev-parse --short HEAD 2>/dev/null || echo 'an unknown commit'), \`--threads 2\`." \
  cornell-integrator-spp cornell-depth cornell-radiosity cornell-hybrid-cheap cornell-adaptive \
  effects-spp-zones effects-adaptive cornell-presets effects-presets
