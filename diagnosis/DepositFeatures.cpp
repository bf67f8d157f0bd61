#include "diagnosis/DepositFeatures.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <fmt/format.h>

#include "diagnosis/MassAlongPath.hpp"
#include "pipeline/Errors.hpp"

namespace rockslide {

namespace {

const char* kQuantileNames[] = {"tail_m", "s10_m", "s50_m", "s90_m", "front_m"};
const double kQuantiles[] = {0.01, 0.10, 0.50, 0.90, 0.99};

double areaOf(const Raster& thickness, double threshold) {
    double cells = 0;
    for (double h : thickness.data()) cells += std::isfinite(h) && h >= threshold;
    return cells * thickness.cellSize() * thickness.cellSize();
}

// metrics.json's key for an observation.yaml scalar (the path's values, as analyse compares).
std::string metricsKey(const std::string& scalar, const nlohmann::json& metrics) {
    if (scalar == "runout_m") return metrics.contains("path_runout_m") ? "path_runout_m" : "runout_m";
    if (scalar == "fall_height_m")
        return metrics.contains("path_fall_height_m") ? "path_fall_height_m" : "fall_height_m";
    return scalar;
}

double metricsValue(const nlohmann::json& metrics, const std::string& key) {
    if (!metrics.contains(key) || !metrics[key].is_number()) return std::nan("");
    return metrics[key].get<double>();
}

bool isStatement(const FeatureSpec& f) {
    return std::isfinite(f.atLeast) || std::isfinite(f.atMost);
}

}  // namespace

std::vector<FeatureSpec> observedFeatures(const Observation& obs, const PathGrid& grid) {
    std::vector<FeatureSpec> out;
    const double cell = grid.chainage.cellSize();
    const double cellArea = cell * cell;
    std::map<std::string, ObservedValue> scalars = obs.scalars();
    if (obs.hasThickness()) {
        const PathSamples samples = samplesAlongPath(obs.deposit(), grid.chainage, grid.offset);
        if (samples.total() <= 0)
            throw ConfigError((obs.folder() / Observation::kThicknessFile).string(), "deposit_thickness.tif",
                              "the observed raster holds no deposit (no cell above 0 m on the DEM grid)",
                              "check the raster's units (m) and that it covers the simulated area");
        for (int k = 0; k < 5; ++k) {
            const FeatureGroup group = (k == 0 || k == 4) ? FeatureGroup::Fit : FeatureGroup::HeldOut;
            out.push_back({kQuantileNames[k], "m", group, massQuantile(samples, kQuantiles[k]), 0, cell});
        }
        // observation.yaml's volume and area, where given, are the field's own values: they win.
        if (!scalars.count("deposit_volume_m3"))
            out.push_back({"volume_m3", "m^3", FeatureGroup::Fit, samples.total(), 0, 0.01 * samples.total()});
        if (!scalars.count("deposit_area_m2")) {
            const double area = areaOf(obs.deposit(), grid.areaThickness);
            out.push_back({"area_m2", "m^2", FeatureGroup::Fit, area, 0, 2 * cellArea});
        }
    }
    for (const auto& [key, value] : scalars) {
        if (!value.given()) continue;
        const std::string name = key == "deposit_volume_m3" ? "volume_m3" : key == "deposit_area_m2" ? "area_m2" : key;
        const double floor = name == "area_m2" ? std::max(2 * cellArea, 0.01 * value.value)
                                               : 0.01 * std::abs(value.value);
        out.push_back({name, key.substr(key.rfind('_') + 1) == "m3" ? "m^3"
                             : key.substr(key.rfind('_') + 1) == "m2" ? "m^2"
                             : key.substr(key.rfind('_') + 1),
                       FeatureGroup::Fit, value.value, value.hasSigma() ? value.sigma : 0.0, floor});
    }
    for (const auto& st : obs.massBeyond()) {
        FeatureSpec f{fmt::format("beyond_{:.0f}_m", st.chainage), "1", FeatureGroup::Fit, 0, 0, 0.05};
        f.atLeast = st.atLeast;
        f.atMost = st.atMost;
        f.observed = std::isfinite(st.atLeast) ? st.atLeast : st.atMost;
        out.push_back(f);
    }
    if (out.empty())
        throw ConfigError(obs.folder().string(), "observation",
                          "the observation defines nothing to compare (no raster, no scalar, no statement)",
                          "add deposit_thickness.tif or scalars to observation.yaml (docs/observation.md)");
    return out;
}

std::vector<double> simulatedFeatures(const std::vector<FeatureSpec>& specs, const Raster& thickness,
                                      const nlohmann::json& metrics, const PathGrid& grid) {
    const PathSamples samples = samplesAlongPath(thickness, grid.chainage, grid.offset);
    std::vector<double> out;
    for (const auto& f : specs) {
        double v = std::nan("");
        for (int k = 0; k < 5; ++k)
            if (f.name == kQuantileNames[k]) v = massQuantile(samples, kQuantiles[k]);
        if (f.name == "volume_m3") v = samples.total();
        else if (f.name == "area_m2") v = areaOf(thickness, grid.areaThickness);
        else if (f.name.rfind("beyond_", 0) == 0) {
            const double s = std::stod(f.name.substr(7));
            v = fractionBeyond(samples, s);
        } else if (f.name == "runout_m" || f.name == "fall_height_m" || f.name == "duration_s")
            v = metricsValue(metrics, metricsKey(f.name, metrics));
        out.push_back(v);
    }
    return out;
}

std::vector<double> meanFeatures(const std::vector<std::vector<double>>& runs) {
    if (runs.empty()) throw Error("meanFeatures: no runs");
    std::vector<double> out(runs.front().size(), 0.0);
    for (std::size_t f = 0; f < out.size(); ++f) {
        double sum = 0;
        int n = 0;
        for (const auto& r : runs)
            if (std::isfinite(r[f])) sum += r[f], ++n;
        out[f] = n ? sum / n : std::nan("");
    }
    return out;
}

std::vector<double> featureScatter(const std::vector<std::vector<double>>& runs) {
    const std::vector<double> mean = meanFeatures(runs);
    std::vector<double> out(mean.size(), 0.0);
    for (std::size_t f = 0; f < out.size(); ++f) {
        double ss = 0;
        int n = 0;
        for (const auto& r : runs)
            if (std::isfinite(r[f])) ss += (r[f] - mean[f]) * (r[f] - mean[f]), ++n;
        out[f] = n >= 2 ? std::sqrt(ss / (n - 1)) : 0.0;
    }
    return out;
}

Misfit featureMisfit(const std::vector<FeatureSpec>& specs, const std::vector<double>& sim,
                     const std::vector<double>& scatter, int runs) {
    if (sim.size() != specs.size() || scatter.size() != specs.size())
        throw Error("featureMisfit: feature vectors of different lengths");
    if (runs < 1) throw Error("featureMisfit: runs must be >= 1");
    Misfit m;
    for (std::size_t f = 0; f < specs.size(); ++f) {
        const FeatureSpec& spec = specs[f];
        const double sigma = std::sqrt(scatter[f] * scatter[f] * (1.0 + 1.0 / runs) +
                                       spec.observedSigma * spec.observedSigma + spec.floor * spec.floor);
        double z = 0;
        if (!std::isfinite(sim[f])) z = 10;
        else if (isStatement(spec)) {
            if (std::isfinite(spec.atLeast) && sim[f] < spec.atLeast) z = (sim[f] - spec.atLeast) / sigma;
            if (std::isfinite(spec.atMost) && sim[f] > spec.atMost) z = (sim[f] - spec.atMost) / sigma;
        } else
            z = (sim[f] - spec.observed) / sigma;
        m.z.push_back(z);
        m.chi2 += z * z;
        ++m.features;
        if (spec.group == FeatureGroup::Fit) m.chi2Fit += z * z, ++m.fitFeatures;
        else m.chi2HeldOut += z * z, ++m.heldOutFeatures;
    }
    return m;
}

nlohmann::json Misfit::toJson(const std::vector<FeatureSpec>& specs, const std::vector<double>& sim) const {
    auto num = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
    nlohmann::json features = nlohmann::json::object();
    for (std::size_t f = 0; f < specs.size() && f < z.size(); ++f)
        features[specs[f].name] = {{"observed", num(specs[f].observed)},
                                   {"simulated", num(sim[f])},
                                   {"z", num(z[f])},
                                   {"unit", specs[f].unit},
                                   {"group", specs[f].group == FeatureGroup::Fit ? "fit" : "held_out"}};
    return {{"chi2", chi2},
            {"chi2_fit", chi2Fit},
            {"chi2_held_out", chi2HeldOut},
            {"features", features}};
}

double nullChi2Quantile(const std::vector<FeatureSpec>& specs, const std::vector<double>& scatter,
                        int ensembleRuns, double p) {
    if (specs.empty()) return 0;
    if (scatter.size() != specs.size()) throw Error("nullChi2Quantile: scatter and features of different lengths");
    if (ensembleRuns < 2) throw Error("nullChi2Quantile: an ensemble of at least two runs");
    if (!(p > 0 && p < 1)) throw Error("nullChi2Quantile: p must be in (0, 1)");
    std::mt19937_64 rng(0x5eedULL + specs.size() * 131 + static_cast<unsigned>(ensembleRuns));
    std::normal_distribution<double> normal;
    std::chi_squared_distribution<double> chi2(ensembleRuns - 1);
    const double inflate = 1.0 + 1.0 / ensembleRuns;
    const int draws = 20000;
    std::vector<double> sums(draws);
    for (double& sum : sums) {
        sum = 0;
        for (std::size_t f = 0; f < specs.size(); ++f) {
            const double fixed = specs[f].observedSigma * specs[f].observedSigma + specs[f].floor * specs[f].floor;
            const double model = scatter[f] * scatter[f] * inflate;
            const double truth = model + fixed;
            if (!(truth > 0)) continue;
            const double estimated = model * chi2(rng) / (ensembleRuns - 1) + fixed;
            const double z = normal(rng);
            sum += z * z * truth / std::max(estimated, 1e-300);
        }
    }
    std::sort(sums.begin(), sums.end());
    return sums[static_cast<std::size_t>(p * (draws - 1))];
}

}  // namespace rockslide
