#include "stages/analyse/ObservationComparison.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rockslide {

Raster resampleOnto(const Raster& source, const Raster& grid) {
    const bool same = source.cols() == grid.cols() && source.rows() == grid.rows() &&
                      std::abs(source.originX() - grid.originX()) <= 1e-6 * grid.cellSize() &&
                      std::abs(source.originY() - grid.originY()) <= 1e-6 * grid.cellSize() &&
                      std::abs(source.cellSize() - grid.cellSize()) <= 1e-9 * grid.cellSize();
    if (same) return source;
    Raster out = grid.likeThis(std::numeric_limits<double>::quiet_NaN());
    for (int r = 0; r < grid.rows(); ++r)
        for (int c = 0; c < grid.cols(); ++c) {
            const double x = grid.cellCenterX(c), y = grid.cellCenterY(r);
            if (source.contains(x, y)) out.at(c, r) = source.sample(x, y);
        }
    return out;
}

ComparisonResult compareWithThickness(const Raster& sim, const Raster& observed,
                                      const ComparisonOptions& o) {
    ComparisonResult res;
    const Raster obs = resampleOnto(observed, sim);
    res.scores = scoresFromCounts(
        confusion(sim, o.simulatedThreshold, obs, o.observedThreshold, o.domain, o.domainMultiple));
    res.scores.cellArea = sim.cellSize() * sim.cellSize();
    res.hasResidual = true;
    res.residual = sim.likeThis(std::numeric_limits<double>::quiet_NaN());
    double sum = 0, sum2 = 0, n = 0;
    for (std::size_t k = 0; k < sim.data().size(); ++k) {
        const double s = sim.data()[k], ob = obs.data()[k];
        if (!std::isfinite(s) || !std::isfinite(ob)) continue;
        const double d = s - ob;
        res.residual.data()[k] = d;
        res.observedVolume += ob * res.scores.cellArea;
        res.simulatedVolume += s * res.scores.cellArea;
        if (s >= o.simulatedThreshold || ob >= o.observedThreshold) {
            sum += d;
            sum2 += d * d;
            n += 1;
            res.residualMaxAbs = std::max(res.residualMaxAbs, std::abs(d));
        }
    }
    res.residualMean = n > 0 ? sum / n : 0;
    res.residualRms = n > 0 ? std::sqrt(sum2 / n) : 0;
    return res;
}

ComparisonResult compareWithOutline(const Raster& sim, const std::vector<Polygon>& outline,
                                    const ComparisonOptions& o) {
    ComparisonResult res;
    const Raster mask = rasterize(outline, sim);
    res.scores = scoresFromCounts(
        confusion(sim, o.simulatedThreshold, mask, 0.5, o.domain, o.domainMultiple));
    res.scores.cellArea = sim.cellSize() * sim.cellSize();
    return res;
}

nlohmann::json ComparisonResult::toJson(const ComparisonOptions& o) const {
    nlohmann::json j = scores.toJson();
    j["negative_domain"] = o.domain == NegativeDomain::Grid ? "grid" : "multiple_of_observed";
    if (o.domain == NegativeDomain::MultipleOfObserved)
        j["negative_domain_multiple"] = o.domainMultiple;
    j["simulated_threshold_m"] = o.simulatedThreshold;
    if (hasResidual) {
        j["observed_threshold_m"] = o.observedThreshold;
        j["residual_mean_m"] = residualMean;
        j["residual_rms_m"] = residualRms;
        j["residual_max_abs_m"] = residualMaxAbs;
        j["observed_volume_m3"] = observedVolume;
        j["simulated_volume_m3"] = simulatedVolume;
    }
    j["definitions"] = {{"csi", "TP / (TP + FP + FN)"},
                        {"hss", "2 (TP TN - FP FN) / ((TP + FN)(FN + TN) + (TP + FP)(FP + TN))"},
                        {"d2pc", "sqrt((1 - TP/(TP+FN))^2 + (FP/(FP+TN))^2)"},
                        {"foc", "(TP + FP) / (TP + FN)"},
                        {"spi",
                         "(CSI + (1 - D2PC) + (1 - min(1, |1 - FoC|))) / 3 (our reading of "
                         "r.avaflow's combined score)"},
                        {"negative_domain",
                         "grid: TN = grid cells outside both areas; multiple_of_observed: TN = k "
                         "(TP + FN) - TP - FP - FN"}};
    return j;
}

}  // namespace rockslide
