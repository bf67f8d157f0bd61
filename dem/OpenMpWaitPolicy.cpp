#include "dem/OpenMpWaitPolicy.hpp"

#include <unistd.h>

#include <cstdlib>

namespace rockslide::dem {

void ensurePassiveOpenMpWait(char** argv) {
    if (std::getenv("OMP_WAIT_POLICY")) return;
    setenv("OMP_WAIT_POLICY", "passive", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: go on with the default policy
}

}  // namespace rockslide::dem
