#pragma once
#include "pipeline/Registry.hpp"

namespace rockslide {

// The explicit list of every stage the CLI knows, in pipeline order.
void registerStages(Registry& registry);

}  // namespace rockslide
