#include "diagnosis/MassAlongPath.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "pipeline/Errors.hpp"
#include "pipeline/JsonNumber.hpp"

namespace rockslide {

namespace {

// Sample indices in increasing chainage (ties in input order, so results are reproducible).
std::vector<std::size_t> order(const PathSamples& p) {
    std::vector<std::size_t> idx(p.s.size());
    std::iota(idx.begin(), idx.end(), 0);
    std::stable_sort(idx.begin(), idx.end(),
                     [&](std::size_t a, std::size_t b) { return p.s[a] < p.s[b]; });
    return idx;
}


}  // namespace

double PathSamples::total() const {
    return std::accumulate(volume.begin(), volume.end(), 0.0);
}

PathSamples samplesAlongPath(const Raster& thickness, const Raster& chainage, const Raster& offset,
                             double maxOffset) {
    if (chainage.cols() != thickness.cols() || chainage.rows() != thickness.rows() ||
        offset.cols() != thickness.cols() || offset.rows() != thickness.rows())
        throw Error(
            "samplesAlongPath: the chainage and offset rasters are not on the thickness raster's "
            "grid");
    PathSamples out;
    const double area = thickness.cellSize() * thickness.cellSize();
    for (std::size_t k = 0; k < thickness.data().size(); ++k) {
        const double h = thickness.data()[k];
        if (!(std::isfinite(h) && h > 0) || !(std::abs(offset.data()[k]) <= maxOffset)) continue;
        out.s.push_back(chainage.data()[k]);
        out.volume.push_back(h * area);
    }
    return out;
}

double massQuantile(const PathSamples& p, double q) {
    if (p.s.empty()) return std::nan("");
    const double target = q * p.total();
    double cum = 0;
    const auto idx = order(p);
    for (std::size_t i : idx) {
        cum += p.volume[i];
        if (cum >= target) return p.s[i];
    }
    return p.s[idx.back()];  // rounding left the sum a hair below q * total
}

double fractionBeyond(const PathSamples& p, double chainage) {
    const double total = p.total();
    if (p.s.empty() || !(total > 0)) return std::nan("");
    double beyond = 0;
    for (std::size_t i = 0; i < p.s.size(); ++i)
        if (p.s[i] > chainage) beyond += p.volume[i];
    return beyond / total;
}

double earthMoversDistance(const PathSamples& a, const PathSamples& b) {
    const double ta = a.total(), tb = b.total();
    if (a.s.empty() || b.s.empty() || !(ta > 0) || !(tb > 0)) return std::nan("");
    // Both step functions F_a, F_b change only at sample chainages: walk them in one sweep and
    // add |F_a - F_b| times the length of each interval between consecutive chainages.
    struct Event {
        double s, da, db;
    };
    std::vector<Event> ev;
    ev.reserve(a.s.size() + b.s.size());
    for (std::size_t i = 0; i < a.s.size(); ++i) ev.push_back({a.s[i], a.volume[i] / ta, 0});
    for (std::size_t i = 0; i < b.s.size(); ++i) ev.push_back({b.s[i], 0, b.volume[i] / tb});
    std::stable_sort(ev.begin(), ev.end(),
                     [](const Event& x, const Event& y) { return x.s < y.s; });
    double fa = 0, fb = 0, w = 0;
    for (std::size_t k = 0; k < ev.size(); ++k) {
        fa += ev[k].da;
        fb += ev[k].db;
        if (k + 1 < ev.size()) w += std::abs(fa - fb) * (ev[k + 1].s - ev[k].s);
    }
    return w;
}

std::vector<double> binAlongPath(const PathSamples& p, double start, double binWidth, int bins) {
    std::vector<double> out(static_cast<std::size_t>(std::max(bins, 0)), 0.0);
    for (std::size_t i = 0; i < p.s.size(); ++i) {
        const double k = std::floor((p.s[i] - start) / binWidth);
        if (k >= 0 && k < bins) out[static_cast<std::size_t>(k)] += p.volume[i];
    }
    return out;
}

AlongPathComparison compareAlongPath(const Raster& observed, const Raster& simulated,
                                     const PathFrame& frame, const AlongPathOptions& o) {
    if (observed.cols() != simulated.cols() || observed.rows() != simulated.rows())
        throw Error("compareAlongPath: the observed and simulated rasters are not on one grid");
    const Raster s = frame.chainage(simulated), l = frame.offset(simulated);
    const PathSamples obs = samplesAlongPath(observed, s, l, o.maxOffset);
    const PathSamples sim = samplesAlongPath(simulated, s, l, o.maxOffset);
    AlongPathComparison c;
    c.binWidth = o.binWidth > 0 ? o.binWidth : simulated.cellSize();
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const PathSamples* p : {&obs, &sim})
        for (double v : p->s) lo = std::min(lo, v), hi = std::max(hi, v);
    int bins = 0;
    if (std::isfinite(lo)) {
        c.binStart = std::floor(lo / c.binWidth) * c.binWidth;
        bins = static_cast<int>(std::floor((hi - c.binStart) / c.binWidth)) + 1;
    }
    c.observedVolume = binAlongPath(obs, c.binStart, c.binWidth, bins);
    c.simulatedVolume = binAlongPath(sim, c.binStart, c.binWidth, bins);
    c.observedTotal = obs.total();
    c.simulatedTotal = sim.total();
    c.observedFront = massQuantile(obs, 0.99);
    c.observedTail = massQuantile(obs, 0.01);
    c.simulatedFront = massQuantile(sim, 0.99);
    c.simulatedTail = massQuantile(sim, 0.01);
    c.earthMoversDistance = earthMoversDistance(obs, sim);
    return c;
}

nlohmann::json AlongPathComparison::toJson() const {
    return {{"bin_start_m", binStart},
            {"bin_width_m", binWidth},
            {"observed_volume_m3", observedVolume},
            {"simulated_volume_m3", simulatedVolume},
            {"observed_total_m3", observedTotal},
            {"simulated_total_m3", simulatedTotal},
            {"volume_difference_m3", simulatedTotal - observedTotal},
            {"observed_front_m", numberOrNull(observedFront)},
            {"observed_tail_m", numberOrNull(observedTail)},
            {"simulated_front_m", numberOrNull(simulatedFront)},
            {"simulated_tail_m", numberOrNull(simulatedTail)},
            {"earth_movers_distance_m", numberOrNull(earthMoversDistance)},
            {"definitions",
             {{"front", "s_0.99: the smallest chainage with 99 % of the volume at or behind it"},
              {"tail", "s_0.01"},
              {"earth_movers_distance",
               "integral |F_obs(s) - F_sim(s)| ds of the normalised cumulative volume "
               "distributions along s"}}}};
}

}  // namespace rockslide
