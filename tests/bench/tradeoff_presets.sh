#!/bin/sh
# Reproduces the tradeoff ladders of docs/ACCURACY.md (the measurements the quality presets were
# chosen from). Usage: tests/bench/tradeoff_presets.sh BUILD_DIR [OUT_DIR]
# Each ladder point renders in its own process; wall times depend on the machine and its load.
set -eu
build=${1:?usage: tradeoff_presets.sh BUILD_DIR [OUT_DIR]}
out=${2:-docs/accuracy}
tessera="$build/tessera"
cornell=scenes/cornell-box/cornell_box.txtpb
cycles=/work/shared/scenes/cornell-box/reference/cycles_ref_128.exr

# 1. Cornell box, 128x128, against Cycles: integrator x samples.
"$tessera" tradeoff "$cornell" -o "$out/cornell-integrator-spp" --res 128x128 --threads 2 \
  --reference "$cycles" --exclude-above 1.5 \
  --knob integrator=path,hybrid --knob spp=4,16,64,256
# 2. Cornell box, path integrator at 64 spp: ray depth.
"$tessera" tradeoff "$cornell" -o "$out/cornell-depth" --res 128x128 --threads 2 \
  --reference "$cycles" --exclude-above 1.5 --integrator path --spp 64 \
  --knob max-depth=2,3,5,8,64
# 3. Cornell box, hybrid at 16 spp: radiosity hemicube resolution x shooting threshold.
"$tessera" tradeoff "$cornell" -o "$out/cornell-radiosity" --res 128x128 --threads 2 \
  --reference "$cycles" --exclude-above 1.5 --integrator hybrid --spp 16 \
  --knob hemicube-resolution=32,64,128 --knob shooting-threshold=0.05,0.01
# 4. Distributed effects (gloss, translucency, soft shadow), 160x120, against a path-traced
#    reference: samples x light zones.
"$tessera" tradeoff scenes/distributed-effects.txtpb -o "$out/effects-spp-zones" --res 160x120 \
  --threads 2 --reference-spp 1024 --knob spp=4,16,64 --knob light-zones=1,4,16
