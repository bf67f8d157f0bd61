#include "diagnosis/ScalarComparison.hpp"

#include <cmath>
#include <utility>

#include "analysis/PointSamples.hpp"
#include "pipeline/JsonNumber.hpp"

namespace rockslide {

namespace {

// The first of `keys` that metrics.json holds as a number, and its value.
std::pair<std::string, double> simulatedValue(const nlohmann::json& metrics,
                                              std::initializer_list<const char*> keys) {
    for (const char* k : keys)
        if (metrics.contains(k) && metrics[k].is_number()) return {k, metrics[k].get<double>()};
    return {*keys.begin(), std::nan("")};
}

}  // namespace

std::vector<ScalarComparison> compareScalars(const Observation& observation,
                                             const nlohmann::json& metrics) {
    std::vector<ScalarComparison> out;
    for (const auto& [key, unit] : Observation::scalarKeys()) {
        const ObservedValue obs = observation.scalar(key);
        if (!obs.given()) continue;
        ScalarComparison c;
        c.key = key;
        c.observed = obs;
        std::pair<std::string, double> sim;
        if (key == "runout_m")
            sim = simulatedValue(metrics, {"path_runout_m", "runout_m"});
        else if (key == "fall_height_m")
            sim = simulatedValue(metrics, {"path_fall_height_m", "fall_height_m"});
        else
            sim = simulatedValue(metrics, {key.c_str()});
        c.simulatedKey = sim.first;
        c.simulated = sim.second;
        c.difference = c.simulated - obs.value;
        if (obs.hasSigma()) c.zScore = c.difference / obs.sigma;
        out.push_back(c);
    }
    return out;
}

nlohmann::json toJson(const std::vector<ScalarComparison>& comparisons) {
    nlohmann::json j = nlohmann::json::object();
    for (const auto& c : comparisons)
        j[c.key] = {{"observed_value", c.observed.value},
                    {"observed_sigma", numberOrNull(c.observed.sigma)},
                    {"simulated_value", numberOrNull(c.simulated)},
                    {"simulated_key", c.simulatedKey},
                    {"difference", numberOrNull(c.difference)},
                    {"z_score", numberOrNull(c.zScore)}};
    return j;
}

nlohmann::json checkMassBeyond(const Observation& observation, const PathSamples& simulated,
                               const PathSamples* observed) {
    nlohmann::json out = nlohmann::json::array();
    for (const MassBeyondStatement& st : observation.massBeyond()) {
        const double f = fractionBeyond(simulated, st.chainage);
        const bool satisfied = std::isfinite(f) && !(f < st.atLeast) && !(f > st.atMost);
        out.push_back(
            {{"chainage_m", st.chainage},
             {"fraction_at_least", numberOrNull(st.atLeast)},
             {"fraction_at_most", numberOrNull(st.atMost)},
             {"simulated_fraction", numberOrNull(f)},
             {"observed_fraction", observed ? numberOrNull(fractionBeyond(*observed, st.chainage))
                                            : nlohmann::json(nullptr)},
             {"satisfied", satisfied}});
    }
    return out;
}

nlohmann::json comparePoints(const Observation& observation, const Raster& maxSpeed,
                             const std::vector<Raster>& speedFields,
                             const std::vector<double>& snapshotTime, double movingSpeed) {
    const auto value = [](const ObservedValue& obs, double sim) {
        const double d = obs.given() ? sim - obs.value : std::nan("");
        return nlohmann::json{
            {"observed_value", numberOrNull(obs.value)},
            {"observed_sigma", numberOrNull(obs.sigma)},
            {"simulated_value", numberOrNull(sim)},
            {"difference", numberOrNull(d)},
            {"z_score", numberOrNull(obs.hasSigma() ? d / obs.sigma : std::nan(""))}};
    };
    nlohmann::json out = nlohmann::json::array();
    for (const ObservedPoint& pt : observation.points()) {
        const PointSample at = samplePoint(pt.x, pt.y, maxSpeed, speedFields, snapshotTime, movingSpeed);
        const double speed = at.maxSpeedMS, arrival = at.arrivalS;
        out.push_back({{"name", pt.name},
                       {"x", pt.x},
                       {"y", pt.y},
                       {"arrival", value(pt.arrival, arrival)},
                       {"max_speed", value(pt.maxSpeed, speed)}});
    }
    return out;
}

}  // namespace rockslide
