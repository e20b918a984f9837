#!/bin/sh
# Runs the 1,000-worker farm simulation (tests/bench/farm_sim) with and without backup leases and
# with the SQLite and the null store, and plots utilisation over time into docs/farm-sim/.
# Usage: sh tests/bench/farm_sim.sh [build-dir]   (about 3 minutes of CPU per run)
set -eu
build=${1:-build}
out=docs/farm-sim
mkdir -p "$out"
"$build/tests/bench/farm_sim" --store null --backup-ms 0 --csv "$out/no-backups.csv" | tee "$out/no-backups.txt"
"$build/tests/bench/farm_sim" --store null --csv "$out/backups-null.csv" | tee "$out/backups-null.txt"
"$build/tests/bench/farm_sim" --store sqlite --csv "$out/backups-sqlite.csv" | tee "$out/backups-sqlite.txt"
gnuplot -e "dir='$out'" tests/bench/farm_sim_plot.gp
