#include "run/RunMetrics.hpp"

#include <algorithm>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "dem/source/PartIds.hpp"
#include "pipeline/Errors.hpp"

namespace rockslide {

std::string partStopTimeDefinition() {
    return fmt::format("the series sample after the last one, after the part's release, at which the 95th percentile "
                       "of its particles' speeds, median-filtered over a {:g} s window centred on the sample, was at "
                       "or above stop_speed_m_s: from then on 95 % of its particles are slower, but for excursions "
                       "shorter than {:g} s (knocks)",
                       kStopFilterWindow, 0.5 * kStopFilterWindow);
}

double rankQuantile(std::vector<double>& values, double q) {
    if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
    const auto k = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
    return values[k];
}

double frontPosition(std::span<const dem::Vec3> positions, const Polyline& path) {
    if (path.segmentCount() == 0) return std::numeric_limits<double>::quiet_NaN();
    std::vector<double> chainage;
    chainage.reserve(positions.size());
    for (const dem::Vec3& p : positions) chainage.push_back(path.project({p.x(), p.y()}, true).s);
    return rankQuantile(chainage, kFrontQuantile);
}

int sourcePartCount(std::span<const std::int32_t> part) {
    for (const std::int32_t p : part)
        if (p < 1) throw Error("part id " + std::to_string(p) + ": the source's part ids are 1..N");
    const dem::PartIdScan scan = dem::scanPartIds(part);
    if (scan.missing)
        throw Error("the part ids run to " + std::to_string(scan.parts) + " but part " + std::to_string(scan.missing) +
                    " has no particle (the parts must be 1..N without gaps)");
    return scan.parts;
}

std::vector<double> partSpeedP95(std::span<const double> speeds, std::span<const std::int32_t> part, int parts) {
    if (speeds.size() != part.size()) throw Error("partSpeedP95: speeds and parts differ in length");
    if (parts < 1) throw Error("partSpeedP95: a source has at least one part");
    std::vector<std::vector<double>> byPart(static_cast<std::size_t>(parts));
    for (std::size_t i = 0; i < speeds.size(); ++i)
        byPart[static_cast<std::size_t>(std::clamp(part[i], 1, parts) - 1)].push_back(speeds[i]);
    std::vector<double> q(static_cast<std::size_t>(parts), 0.0);
    for (std::size_t g = 0; g < q.size(); ++g) q[g] = byPart[g].empty() ? 0.0 : rankQuantile(byPart[g], kPartSpeedQuantile);
    return q;
}

double partStopTime(const std::vector<double>& time, const std::vector<double>& p95, int part, double releaseTime,
                    double stopSpeed) {
    const std::size_t T = time.size();
    if (T == 0) return std::numeric_limits<double>::quiet_NaN();
    const std::size_t parts = p95.size() / T;
    if (parts == 0 || p95.size() != T * parts) throw Error("partStopTime: the part speed series is not T x P");
    if (part < 1 || static_cast<std::size_t>(part) > parts)
        throw Error("partStopTime: part " + std::to_string(part) + " is not in 1.." + std::to_string(parts));
    const auto speed = [&](std::size_t k) { return p95[k * parts + static_cast<std::size_t>(part - 1)]; };
    // Sample k's filtered p95: the median (the lower one of an even count) of the samples after
    // the release within half the window of it, the edges inclusive to a billionth of a second.
    const double half = 0.5 * kStopFilterWindow + 1e-9;
    std::vector<double> window;
    const auto movingAt = [&](std::size_t k) {
        const auto first = std::lower_bound(time.begin(), time.end(), time[k] - half);
        const auto last = std::upper_bound(time.begin(), time.end(), time[k] + half);
        window.clear();
        for (auto it = first; it != last; ++it)
            if (*it > releaseTime) window.push_back(speed(static_cast<std::size_t>(it - time.begin())));
        return !(rankQuantile(window, 0.5) < stopSpeed);
    };
    // The last sample after the release that is moving, found from the end (the times ascend,
    // so the samples after the release are a suffix): the early stop asks this after every
    // sample, and a part in motion answers at its last one.
    for (std::size_t k = T; k-- > 0 && time[k] > releaseTime;)
        if (movingAt(k)) return k + 1 == T ? std::numeric_limits<double>::quiet_NaN() : time[k + 1];
    return std::numeric_limits<double>::quiet_NaN();
}

}  // namespace rockslide
