#!/usr/bin/env bash
# Runs the engine's multi-threaded tests under ThreadSanitizer.
# GCC's libgomp is not instrumented, so TSan reports its barriers as races; LLVM's OpenMP runtime
# with Archer (its OMPT tool that tells TSan about OpenMP synchronisation) is. Needs clang and
# libomp-dev (Debian: apt-get install -y clang libomp-dev).
# usage: scripts/tsan.sh [BUILD_DIR]   (default /tmp/rockslide-tsan)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-/tmp/rockslide-tsan}"
archer="$(ls /usr/lib/llvm-*/lib/libarcher.so 2>/dev/null | sort -V | tail -1)"
[ -n "$archer" ] || { echo "tsan.sh: libarcher.so not found (apt-get install -y clang libomp-dev)" >&2; exit 2; }
tests=(unit_dem_Simulation unit_dem_BlockShare physics_dem_energy physics_dem_mesh_contacts physics_dem_bond_ucs unit_dem_source_packer)
CC=clang CXX=clang++ cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo \
  -DCMAKE_C_FLAGS=-fsanitize=thread -DCMAKE_CXX_FLAGS=-fsanitize=thread \
  -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread -DCMAKE_SHARED_LINKER_FLAGS=-fsanitize=thread >/dev/null
cmake --build "$build" --target "${tests[@]}"
export OMP_TOOL_LIBRARIES="$archer" OMP_WAIT_POLICY=passive
export TSAN_OPTIONS="ignore_noninstrumented_modules=1 halt_on_error=0 exitcode=66"
status=0
for t in "${tests[@]}"; do
  log="$build/$t.tsan.log"
  if "$build/tests/$t" >"$log" 2>&1; then rc=0; else rc=$?; fi
  races=$(grep -c 'WARNING: ThreadSanitizer' "$log" || true)
  echo "$t: exit $rc, $races race reports (log: $log)"
  [ "$rc" -eq 0 ] && [ "$races" -eq 0 ] || status=1
done
exit $status
