#!/usr/bin/env bash
# Cost per particle: avalanche-bench's scenario (docs/bench-scenario.md) scaled from 12,500 to
# 100,000 and 1,000,000 particles by bench/data/gen_particles.py --nx --ny (a longer block and a
# wider channel, the same lattice and packing), each run for the same steps on the same threads.
# Prints per size the engine's rate, its own estimate of bytes per particle and the process's
# peak resident memory per particle.
#   bench/scaling.sh [build-dir]      THREADS ("2": thread counts), STEPS (5000), RUNS (1),
#                                     SIZES ("50x25 100x100 400x250": NX x NY), BENCH_WORK (/tmp/rockslide-bench)
# SIZES="25x10 50x10 50x25" THREADS="1 2" STEPS=20000 compares one and two threads on small systems
# (the engine runs a system below 2,048 particles on one thread: dem/Simulation.hpp).
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
THREADS=${THREADS:-2}; STEPS=${STEPS:-5000}; RUNS=${RUNS:-1}; SIZES=${SIZES:-50x25 100x100 400x250}
work="${BENCH_WORK:-/tmp/rockslide-bench}/scaling"
mkdir -p "$work"
for spec in $SIZES; do
  nx=${spec%x*}; ny=${spec#*x}
  n=$((nx * ny * 10)); dir="$work/${nx}x${ny}"
  [ -f "$dir/particles.txt" ] || python3 "$here/bench/data/gen_particles.py" --nx "$nx" --ny "$ny" --out "$dir" > /dev/null
  for ((r = 1; r <= RUNS; r++)); do for t in $THREADS; do
    out=$( { /usr/bin/time -f "max_rss_kb=%M" "$build/bench/rockslide-bench" avalanche --threads "$t" \
              --steps "$STEPS" --data "$dir"; } 2>&1 )
    rate=$(sed -n 's/.*particle_steps_per_s=\([^ ]*\).*/\1/p' <<< "$out" | tail -1)
    bpp=$(sed -n 's/.*bytes_per_particle=\([^ ]*\).*/\1/p' <<< "$out")
    z=$(sed -n 's/.* Z=\([^ ]*\).*/\1/p' <<< "$out")
    rss=$(sed -n 's/^max_rss_kb=\(.*\)/\1/p' <<< "$out")
    awk -v n="$n" -v t="$t" -v s="$STEPS" -v rate="$rate" -v bpp="$bpp" -v z="$z" -v rss="$rss" 'BEGIN {
      printf("scaling particles=%d threads=%d steps=%d particle_steps_per_s=%s Z=%s engine_bytes_per_particle=%s peak_rss_bytes_per_particle=%.0f\n",
             n, t, s, rate, z, bpp, rss * 1024 / n) }'
  done; done
done
