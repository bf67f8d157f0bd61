#include "analysis/MotionMetrics.hpp"

#include "terrain/SiteRelease.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "pipeline/Errors.hpp"
#include "run/RunMetrics.hpp"

namespace rockslide {

namespace {
nlohmann::json num(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}
}  // namespace

double settleTime(const std::vector<double>& time, const std::vector<double>& values,
                  double threshold) {
    if (time.empty() || values.size() != time.size())
        throw Error("settleTime: time and values must have the same non-zero length");
    if (!(values.back() < threshold)) return std::numeric_limits<double>::quiet_NaN();
    std::size_t k = values.size() - 1;
    while (k > 0 && values[k - 1] < threshold) --k;
    return time[k];
}

MotionMetrics computeMotion(const SimulationSeries& s, double durationSpeed) {
    const std::size_t T = s.time.size();
    if (T == 0) throw Error("simulation.h5: /series/time is empty");
    if (s.maxSpeed.size() != T || s.meanSpeed.size() != T)
        throw Error(
            "simulation.h5: /series/max_speed and /series/mean_speed must have the length of "
            "/series/time");
    const std::size_t M = s.monitorPart.size();
    if (s.monitorVelocity.size() != T * M * 3)
        throw Error("simulation.h5: /series/monitor_velocity must be T x M x 3 (T = " +
                    std::to_string(T) + ", M = " + std::to_string(M) + ")");
    MotionMetrics m;
    m.endTime = s.time.back();
    m.stopSpeed = s.stopSpeed;
    const auto peak = std::max_element(s.maxSpeed.begin(), s.maxSpeed.end());
    m.peakSpeed = *peak;
    m.peakSpeedTime = s.time[static_cast<std::size_t>(peak - s.maxSpeed.begin())];
    m.duration = settleTime(s.time, s.meanSpeed, durationSpeed);
    if (s.frontPosition.size() == T) {
        const auto f = std::max_element(s.frontPosition.begin(), s.frontPosition.end());
        m.maxFrontPosition = *f;
        m.maxFrontPositionTime = s.time[static_cast<std::size_t>(f - s.frontPosition.begin())];
    } else {
        m.maxFrontPosition = m.maxFrontPositionTime = std::numeric_limits<double>::quiet_NaN();
    }
    std::map<int, std::vector<std::size_t>> byPart;
    for (std::size_t j = 0; j < M; ++j) byPart[s.monitorPart[j]].push_back(j);
    for (const auto& [part, ids] : byPart) {
        PartMotion p;
        p.monitors = static_cast<int>(ids.size());
        for (std::size_t t = 0; t < T; ++t) {
            for (std::size_t j : ids) {
                const double* v = &s.monitorVelocity[(t * M + j) * 3];
                const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
                if (speed > p.peakSpeed) {
                    p.peakSpeed = speed;
                    p.peakTime = s.time[t];
                }
                p.peakAbsVx = std::max(p.peakAbsVx, std::abs(v[0]));
                p.peakAbsVy = std::max(p.peakAbsVy, std::abs(v[1]));
                p.peakUpVz = std::max(p.peakUpVz, v[2]);
                p.peakDownVz = std::max(p.peakDownVz, -v[2]);
            }
        }
        p.stopTime = std::numeric_limits<double>::quiet_NaN();
        m.parts[part] = p;
    }
    m.partNames = s.partNames;
    if (!s.partSpeedP95.empty() && !s.partReleaseTime.empty()) {
        const std::size_t P = s.partReleaseTime.size();
        if (s.partSpeedP95.size() != T * P)
            throw Error("simulation.h5: /series/part_speed_p95 must be T x P (T = " + std::to_string(T) +
                        ", P = " + std::to_string(P) + " release times in /parts/release_time)");
        for (int part = 1; part <= static_cast<int>(P); ++part)
            m.parts[part].stopTime =
                partStopTime(s.time, s.partSpeedP95, part, s.partReleaseTime[static_cast<std::size_t>(part) - 1], s.stopSpeed);
    }
    return m;
}

nlohmann::json MotionMetrics::toJson() const {
    nlohmann::json parts = nlohmann::json::object();
    for (const auto& [id, p] : this->parts)
        parts[sitePartName(partNames, id)] = {{"monitors", p.monitors},
                               {"stop_time_s", num(p.stopTime)},
                               {"peak_monitor_speed_m_s", p.peakSpeed},
                               {"peak_monitor_speed_time_s", p.peakTime},
                               {"peak_abs_vx_m_s", p.peakAbsVx},
                               {"peak_abs_vy_m_s", p.peakAbsVy},
                               {"peak_up_vz_m_s", p.peakUpVz},
                               {"peak_down_vz_m_s", p.peakDownVz}};
    return {{"peak_speed_m_s", peakSpeed},
            {"peak_speed_time_s", peakSpeedTime},
            {"duration_s", num(duration)},
            {"simulated_time_s", endTime},
            {"max_front_position_m", num(maxFrontPosition)},
            {"max_front_position_time_s", num(maxFrontPositionTime)},
            {"parts", parts}};
}

}  // namespace rockslide
