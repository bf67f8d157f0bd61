#include "dem/OpenMpWaitPolicy.hpp"

#include <unistd.h>

#include <cstdlib>

namespace rockslide::dem {

void ensureBoundedOpenMpWait(char** argv) {
    if (std::getenv("OMP_WAIT_POLICY") || std::getenv("GOMP_SPINCOUNT")) return;
    setenv("GOMP_SPINCOUNT", "30000", 1);
    execv("/proc/self/exe", argv);  // returns only on failure: go on with the default policy
}

}  // namespace rockslide::dem
