#!/usr/bin/env bash
# The diagnosis's blind suite: twins of every kind, each diagnosed without its truth, and the
# table of how often the withheld effect is named (docs/diagnosis.md, "The blind suite").
#
#   bench/diagnose-twins.sh [CONFIG] [OUT] [SEEDS]
#     CONFIG  default configs/diagnosis-chute.yaml (configs/reduced.yaml: the reduced Wenjiagou)
#     OUT     default outputs/diagnose-twins
#     SEEDS   default "1 2 3 4"
# Environment: JOBS (default 2) simulations at once; ROCKSLIDE (default build/rockslide); KINDS
# (default all six: none calibration friction_zone velocity_weakening entrainment terrain_change).
# Each twin's truth goes to OUT/<kind>-<seed>.truth.json and is moved out of the observation's
# reach (OUT/truth/) before its diagnosis runs; the table is OUT/table.md (python3).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
config=${1:-$here/configs/diagnosis-chute.yaml}
out=${2:-$here/outputs/diagnose-twins}
seeds=${3:-"1 2 3 4"}
rockslide=${ROCKSLIDE:-$here/build/rockslide}
jobs=${JOBS:-2}
kinds=${KINDS:-"none calibration friction_zone velocity_weakening entrainment terrain_change"}
mkdir -p "$out/truth" "$out/twins" "$out/diagnoses"
start=$(date +%s)
for kind in $kinds; do
  for seed in $seeds; do
    name=$kind-$seed
    if [[ ! -f $out/diagnoses/$name/diagnosis.json ]]; then
      "$rockslide" twin "$config" --effect "$kind" --seed "$seed" --out "$out/twins/$name" 2>"$out/twins/$name.log"
      mv "$out/twins/$name.truth.json" "$out/truth/$name.truth.json"
      t0=$(date +%s)
      "$rockslide" diagnose "$config" --observation "$out/twins/$name" --out "$out/diagnoses/$name" \
        --jobs "$jobs" >/dev/null 2>"$out/diagnoses/$name.log"
      echo "$name: $(python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d['effect'], d['simulations'], 'simulations')" "$out/diagnoses/$name/diagnosis.json") in $(( $(date +%s) - t0 )) s"
    fi
  done
done
python3 "$here/bench/diagnose_twins_table.py" "$out" | tee "$out/table.md"
echo "blind suite: $(( $(date +%s) - start )) s"
