#!/usr/bin/env bash
# The workload users run, timed beside the peer yardstick: per round, interleaved,
#   LAMMPS's 1-rank avalanche-bench run (bench/peers/run_lammps.sh),
#   ours on the same scenario at 1 and 2 threads (rockslide-bench avalanche),
#   the reduced Wenjiagou pipeline, every stage forced, on one core (taskset -c 0),
#   the main job (configs/wenjiagou.yaml), every stage forced, on its two threads;
# then the medians over the rounds. For each pipeline run: the whole wall time, the simulate
# stage's wall and loop time and its rate (simulate/summary.json; rockslide bench wenjiagou
# prints the same rate for one run).
#   bench/workload.sh [build-dir]     RUNS (3), MAIN (1: include the main job; 0: skip it)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
RUNS=${RUNS:-3}; MAIN=${MAIN:-1}
cd "$here"
median() { sort -g | awk '{v[NR]=$1} END{print (NR%2 ? v[(NR+1)/2] : 0.5*(v[NR/2]+v[NR/2+1]))}'; }
declare -A all
add() { all[$1]="${all[$1]:-} $2"; }
pipeline() {  # name config launcher...: runs it forced, prints and records its times
  local name=$1 config=$2; shift 2
  local t0 t1 s
  t0=$(date +%s.%N)
  "$@" "$build/rockslide" run "$config" --force --set "run=workload-$name" > "/tmp/workload-$name.log" 2>&1
  t1=$(date +%s.%N)
  s="outputs/workload-$name/simulate/summary.json"
  local wall sim loop rate steps
  wall=$(echo "$t1 - $t0" | bc)
  read -r sim loop rate steps < <(python3 -c "import json; d = json.load(open('$s')); print(d['wall_time_s'], d['loop_time_s'], d['particle_steps_per_s'], d['steps'])")
  printf '%s whole_s=%.1f simulate_s=%.1f loop_s=%.1f steps=%s particle_steps_per_s=%.4g\n' "$name" "$wall" "$sim" "$loop" "$steps" "$rate"
  add "$name.whole" "$wall"; add "$name.simulate" "$sim"; add "$name.loop" "$loop"; add "$name.rate" "$rate"
}
for run in $(seq "$RUNS"); do
  echo "# round $run"
  lammps=$(bench/peers/run_lammps.sh 1 2>/dev/null | awk '{print $3}')
  echo "lammps_1rank particle_steps_per_s=$lammps"; add lammps "$lammps"
  for t in 1 2; do
    ours=$("$build/bench/rockslide-bench" avalanche --threads "$t" | awk -F= '/^avalanche-bench/{print $3}')
    echo "ours_avalanche_${t}thread particle_steps_per_s=$ours"; add "ours$t" "$ours"
  done
  pipeline reduced configs/reduced.yaml taskset -c 0
  if [ "$MAIN" = 1 ]; then pipeline main configs/wenjiagou.yaml env; fi
done
echo "# medians of $RUNS"
for k in lammps ours1 ours2 reduced.whole reduced.simulate reduced.loop reduced.rate main.whole main.simulate main.loop main.rate; do
  [ -n "${all[$k]:-}" ] || continue
  echo "median $k $(echo ${all[$k]} | tr ' ' '\n' | median)"
done
m() { echo ${all[$1]} | tr ' ' '\n' | median; }
awk -v l="$(m lammps)" -v o1="$(m ours1)" -v o2="$(m ours2)" -v r="$(m reduced.rate)" 'BEGIN {
  printf("ratios ours_avalanche_1thread/lammps=%.2f ours_avalanche_2threads/lammps=%.2f ours_avalanche_1thread/reduced_wenjiagou=%.2f\n", o1/l, o2/l, o1/r) }'
if [ "$MAIN" = 1 ]; then
  awk -v o2="$(m ours2)" -v r="$(m main.rate)" 'BEGIN { printf("ratio ours_avalanche_2threads/main_wenjiagou=%.2f\n", o2/r) }'
fi
