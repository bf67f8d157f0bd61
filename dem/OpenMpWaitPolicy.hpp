#pragma once
// OpenMP threads that spin at barriers wait a whole time slice at each one when the machine is
// oversubscribed (measured on a shared 2-core machine: 2 threads > 10x slower than 1, and 85 % of a
// small bonded run inside libgomp). libgomp reads OMP_WAIT_POLICY once, when it loads, so an
// executable that wants passive waiting must set it and restart itself before any OpenMP call.

namespace rockslide::dem {

// If OMP_WAIT_POLICY is unset: sets it to "passive" and re-executes /proc/self/exe with `argv`.
// Returns (and changes nothing) when the caller already chose a policy, or if exec fails.
void ensurePassiveOpenMpWait(char** argv);

}  // namespace rockslide::dem
