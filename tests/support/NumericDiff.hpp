#pragma once
// Tolerance-aware comparison of two JSON documents (after MercuryDPM's self-test diffs):
// numbers agree when |a - b| <= abs + rel * |b|; strings, booleans and structure must match.
// Returns one line per difference (empty when they agree).
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace rockslide::testing {

inline void numericDiff(const nlohmann::json& actual, const nlohmann::json& expected, double rel,
                        double abs, const std::string& path, std::vector<std::string>& out) {
    if (expected.is_number() && actual.is_number()) {
        const double a = actual.get<double>(), b = expected.get<double>();
        if (!(std::fabs(a - b) <= abs + rel * std::fabs(b)))
            out.push_back(fmt::format("{}: {} vs expected {} (tolerance {} + {}·|expected|)", path, a, b, abs, rel));
        return;
    }
    if (expected.type() != actual.type()) {
        out.push_back(fmt::format("{}: type {} vs expected {}", path, actual.type_name(), expected.type_name()));
        return;
    }
    if (expected.is_object()) {
        for (const auto& [k, v] : expected.items()) {
            if (!actual.contains(k))
                out.push_back(path + "." + k + ": missing");
            else
                numericDiff(actual[k], v, rel, abs, path + "." + k, out);
        }
    } else if (expected.is_array()) {
        if (expected.size() != actual.size()) {
            out.push_back(fmt::format("{}: {} items vs expected {}", path, actual.size(), expected.size()));
            return;
        }
        for (std::size_t i = 0; i < expected.size(); ++i)
            numericDiff(actual[i], expected[i], rel, abs, fmt::format("{}[{}]", path, i), out);
    } else if (expected != actual) {
        out.push_back(fmt::format("{}: {} vs expected {}", path, actual.dump(), expected.dump()));
    }
}

inline std::vector<std::string> numericDiff(const nlohmann::json& actual, const nlohmann::json& expected,
                                            double rel, double abs = 0.0) {
    std::vector<std::string> out;
    numericDiff(actual, expected, rel, abs, "$", out);
    return out;
}

}  // namespace rockslide::testing
