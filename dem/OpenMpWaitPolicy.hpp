#pragma once
// How OpenMP threads wait at barriers. libgomp's default spins ~300,000 iterations (about a
// millisecond) before sleeping: on an oversubscribed machine each barrier then costs a whole
// time slice (measured on a shared 2-core machine: 2 threads > 10x slower than 1, 85 % of a
// small bonded run inside libgomp). Fully passive waiting (sleep at once) avoids that but pays a
// futex wake-up at every parallel region: 13 % of the 2-thread avalanche benchmark on a quiet
// machine. A bounded spin (GOMP_SPINCOUNT=30000, tens of microseconds) covers the short serial
// gaps between a step's parallel regions and still sleeps long before a time slice is over:
// within 3 % of active spinning when quiet, and no catastrophe when loaded. libgomp reads these
// variables once, when it loads, so an executable must set them and restart itself before any
// OpenMP call.

namespace rockslide::dem {

// If neither OMP_WAIT_POLICY nor GOMP_SPINCOUNT is set: sets GOMP_SPINCOUNT=30000 and
// re-executes /proc/self/exe with `argv`. Returns (and changes nothing) when the caller already
// chose, or if exec fails.
void ensureBoundedOpenMpWait(char** argv);

}  // namespace rockslide::dem
