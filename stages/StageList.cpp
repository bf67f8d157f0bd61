#include "stages/StageList.hpp"

namespace rockslide {

void registerStages(Registry& registry) {
    (void)registry;
}

}  // namespace rockslide
