#pragma once
// A number in an output JSON file: NaN and infinities (a quantity that does not exist, such as a
// part that never stopped) are written as null, since JSON has no NaN.
#include <cmath>

#include <nlohmann/json.hpp>

namespace rockslide {

inline nlohmann::json numberOrNull(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace rockslide
