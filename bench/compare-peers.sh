#!/usr/bin/env bash
# Runs avalanche-bench in our engine and in the peers (LAMMPS, LIGGGHTS), back to back, at 1 and
# 2 threads, and prints particle-steps/s with the ratios ours/peer for each thread count.
# The scenario, and what the peer folder must hold: docs/bench-scenario.md.
# usage: bench/compare-peers.sh [BUILD_DIR] ; PEER_BENCH (the peer benchmark folder, with
#        run_lammps.sh and run_liggghts.sh; default bench/peers), STEPS (20000),
#        THREADS ("1 2"), REPEAT (1), RUNS (1)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
peer="${PEER_BENCH:-$here/bench/peers}"
for code in lammps liggghts; do
  if [ ! -x "$peer/run_$code.sh" ]; then
    echo "compare-peers.sh: $peer/run_$code.sh not found: set PEER_BENCH to the peer benchmark folder (docs/bench-scenario.md)" >&2
    exit 2
  fi
done
export STEPS="${STEPS:-20000}"
# The cores of a shared (virtual) machine need not run at the same speed, nor sit as close to
# each other from one minute to the next: on the project's machine one of the two ran at a 20-33 %
# lower rate than the other for minutes at a time, and the same 2-thread run of ours gave 2.4e7 or
# 3.0e7 particle-steps/s with both cores at full speed. So each round starts by timing 2,000
# steps on each core alone (1 thread, pinned) and the cache-line round trip between the
# first two cores: compare the 2-thread ratios of rounds whose cores agree.
probe_cores() {
  command -v taskset >/dev/null || return 0
  local cores=()
  for c in $(taskset -pc $$ | awk -F': ' '{print $2}' | tr ',' ' '); do
    case "$c" in *-*) cores+=($(seq "${c%-*}" "${c#*-}")) ;; *) cores+=("$c") ;; esac
  done
  for cc in "${cores[@]}"; do
    r=$(taskset -c "$cc" "$build/bench/rockslide-bench" avalanche --threads 1 --steps 2000 | awk -F= '/^avalanche-bench/{print $3}')
    echo "core=$cc ours_1thread_2000steps=$r"
  done
  if [ "${#cores[@]}" -ge 2 ]; then "$build/bench/rockslide-bench" cores "${cores[0]}" "${cores[1]}" || true; fi
}
# RUNS=N runs each program N times per thread count, interleaved (ours, LAMMPS, LIGGGHTS, ours,
# ...), so that a minute of a slow host falls on all three alike, and then prints the medians
# of each and their ratios ("median" lines) beside the single runs.
median() { sort -g | awk '{v[NR]=$1} END{print (NR%2 ? v[(NR+1)/2] : 0.5*(v[NR/2]+v[NR/2+1]))}'; }
for rep in $(seq "${REPEAT:-1}"); do
  probe_cores
  for t in ${THREADS:-1 2}; do
    all_ours=""; all_lammps=""; all_liggghts=""
    for run in $(seq "${RUNS:-1}"); do
      # (Not `tee /dev/stderr`: with stderr sent to a file, opening /dev/stderr truncates it.)
      out=$("$build/bench/rockslide-bench" avalanche --threads "$t" --steps "$STEPS")
      echo "$out" >&2
      ours=$(echo "$out" | awk -F= '/^avalanche-bench/{print $3}')
      all_ours="$all_ours $ours"
      for code in lammps liggghts; do
        line=$("$peer/run_$code.sh" "$t")
        rate=$(echo "$line" | awk '{print $3}')
        if [ "$code" = lammps ]; then all_lammps="$all_lammps $rate"; else all_liggghts="$all_liggghts $rate"; fi
        awk -v o="$ours" -v p="$rate" -v c="$code" -v t="$t" \
          'BEGIN{printf("threads=%s ours=%.4g %s=%.4g ratio=%.2f\n", t, o, c, p, o/p)}'
      done
    done
    if [ "${RUNS:-1}" -gt 1 ]; then
      mo=$(echo $all_ours | tr ' ' '\n' | median)
      for code in lammps liggghts; do
        if [ "$code" = lammps ]; then v="$all_lammps"; else v="$all_liggghts"; fi
        mp=$(echo $v | tr ' ' '\n' | median)
        awk -v o="$mo" -v p="$mp" -v c="$code" -v t="$t" -v n="${RUNS}" \
          'BEGIN{printf("threads=%s median_of=%s ours=%.4g %s=%.4g ratio=%.2f\n", t, n, o, c, p, o/p)}'
      done
    fi
  done
done
