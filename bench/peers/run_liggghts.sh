#!/bin/bash
# avalanche-bench in LIGGGHTS (Debian's package; docs/bench-scenario.md). usage: STEPS=20000 bench/peers/run_liggghts.sh [n_mpi_ranks]
# stdout: "liggghts <ranks> <particle_steps_per_s>" from LIGGGHTS's own "Loop time"; details on stderr, the log in $BENCH_WORK/logs/.
# The initial state is bench/data/gen_particles.py's (run in the work folder; particles.data is generated, not stored).
set -euo pipefail
NP=${1:-1}; STEPS=${STEPS:-20000}; N=12500
S="$(cd "$(dirname "$0")" && pwd)"; D=${BENCH_WORK:-/tmp/rockslide-bench}
mkdir -p "$D/logs" "$D/common" "$D/liggghts"
cp "$S/../data/gen_particles.py" "$D/common/"
[ -f "$D/common/particles.data" ] || python3 "$D/common/gen_particles.py" >&2
cp "$S/liggghts/in.bench" "$D/liggghts/"
cd "$D/liggghts"
LOG="$D/logs/liggghts_np${NP}_s${STEPS}.log"
if [ "$NP" -gt 1 ]; then PRE="mpirun --allow-run-as-root -np $NP"; else PRE=""; fi
T0=$(date +%s.%N)
$PRE liggghts -in in.bench -var steps "$STEPS" -var thev $((STEPS/10)) -echo none -log none > "$LOG" 2>&1 || true
T1=$(date +%s.%N)
LOOP=$(awk '/^Loop time of/{print $4}' "$LOG")
[ -z "$LOOP" ] && { echo "liggghts $NP FAILED (see $LOG)"; exit 1; }
ZEND=$(awk 'NF==7 && $1 ~ /^[0-9]+$/ && $2=="'$N'"{z=$4} END{print z}' "$LOG")
awk -v l="$LOOP" -v w="$(echo "$T1-$T0" | bc)" -v z="$ZEND" -v n=$N -v s="$STEPS" -v np="$NP" \
  'BEGIN{printf("# liggghts np=%s steps=%s loop_time=%.2f s process_wall=%.2f s Z_pp(end)=%s\n",np,s,l,w,z) > "/dev/stderr"; printf("liggghts %s %.4g\n",np,n*s/l)}'
