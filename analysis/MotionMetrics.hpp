#pragma once
// Timing of the event from simulation.h5's /series (sampled every 0.1 s).
//   peak speed       max over t of /series/max_speed, and its time;
//   duration         the time after which /series/mean_speed stays below durationSpeed for the
//                    rest of the series (NaN when it never settles: the run ended while moving);
//   part stop time   run/RunMetrics' partStopTime (the one definition simulate uses too): 95 %
//                    of the part's particles below simulate's stop speed from the end of its
//                    motion after its release to the end of the series (/series/part_speed_p95,
//                    /parts/release_time, /parts/stop_time's stop_speed_m_s); NaN while still
//                    moving or when it never moved;
//   part peaks       per part, the largest monitor speed and its time, and the largest
//                    |vx|, |vy|, +vz and -vz of its monitors (the paper's Fig. 14 quantities).
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rockslide {

struct SimulationSeries {
    std::vector<double> time, maxSpeed, meanSpeed, frontPosition;  // T each (front may be empty)
    std::vector<double> monitorVelocity;                           // T x M x 3
    std::vector<std::int32_t> monitorPart;                         // M
    std::vector<double> partSpeedP95;  // T x P: 95th-percentile speed of the parts 1..P (may be empty)
    std::vector<double> partReleaseTime;  // P, s (empty: part stop times are NaN)
    std::vector<std::string> partNames;   // names of the parts 1..P (site.json); empty: their numbers
    double stopSpeed = 0;                 // m/s, simulate's stop_speed_m_s
};

struct PartMotion {
    double stopTime = 0;  // NaN: still moving at the end, or no part speed series
    double peakSpeed = 0, peakTime = 0;
    double peakAbsVx = 0, peakAbsVy = 0, peakUpVz = 0, peakDownVz = 0;
    int monitors = 0;
};

struct MotionMetrics {
    double peakSpeed = 0, peakSpeedTime = 0, duration = 0, endTime = 0;
    double maxFrontPosition = 0, maxFrontPositionTime = 0;  // NaN without a front series
    double stopSpeed = 0;                                   // m/s, of the parts' stop times
    std::map<int, PartMotion> parts;                        // by part id 1..P
    std::vector<std::string> partNames;                     // of ids 1..P (terrain/SiteRelease.hpp's sitePartName)
    nlohmann::json toJson() const;
};

// Throws rockslide::Error on inconsistent lengths or an empty series.
MotionMetrics computeMotion(const SimulationSeries& series, double durationSpeed);

// The time after which `values` stays below `threshold` (the first sample of the final run of
// samples below it); NaN if the last sample is not below it.
double settleTime(const std::vector<double>& time, const std::vector<double>& values,
                  double threshold);

}  // namespace rockslide
