#pragma once
// The metrics of an avalanche run, each defined once: sampled during the run (AvalancheRun
// records them every series interval, and any early stop reads them) and derived from the
// stored series afterwards (analyse's motion metrics). Local frame, SI units.
//   front position    the 99th percentile of the particles' chainage along the travel path (the
//                     path's last segment runs on as a ray, so it is never capped at its end),
//                     so that a few stray particles do not lead the front;
//   part speed p95    per source part (1..P, any P >= 1), the 95th percentile of its particles'
//                     speeds;
//   part stop time    the sample after the last one, after the part's release, at which its p95
//                     speed, median-filtered over a window of kStopFilterWindow seconds centred on
//                     the sample, is at or above the stop speed: from then on to the end of the
//                     series 95 % of the part's particles are slower than the stop speed, but for
//                     excursions shorter than half the window (the paper's parts' stop times). The
//                     filter keeps a knock from ending a part's rest: a late sphere striking a
//                     deposit shakes some of its particles above the stop speed for a tenth of a
//                     second, and the bare rule would date the part's stop after it. A p95 that
//                     falls steadily through the stop speed is unchanged by a median. NaN when the
//                     part is still moving at the last sample, or never moved after its release
//                     (or was never released).
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "dem/Types.hpp"
#include "terrain/Polyline.hpp"

namespace rockslide {

constexpr double kFrontQuantile = 0.99;
constexpr double kPartSpeedQuantile = 0.95;
constexpr double kStopFilterWindow = 1.0;  // s, the part stop time's median filter (centred)

// The part stop time's definition in words, for the files that report it.
std::string partStopTimeDefinition();

// The value of rank floor(q (n - 1)) in ascending order (values are reordered); NaN when empty.
double rankQuantile(std::vector<double>& values, double q);

// NaN when the path has no segment.
double frontPosition(std::span<const dem::Vec3> positions, const Polyline& path);

// The number of source parts P of the particles' part ids: the largest id. Throws Error when an
// id is below 1 or an id in 1..P has no particle (the parts are 1..P without gaps).
int sourcePartCount(std::span<const std::int32_t> part);

// Per part 1..parts (index part - 1; ids outside 1..parts count to the nearest part); 0 for a
// part without particles.
std::vector<double> partSpeedP95(std::span<const double> speeds, std::span<const std::int32_t> part, int parts);

// `time` is the series' ascending sample times, `partSpeedP95` the stored series, T x P
// (sample-major; P from its length); `part` is 1..P.
double partStopTime(const std::vector<double>& time, const std::vector<double>& partSpeedP95, int part,
                    double releaseTime, double stopSpeed);

}  // namespace rockslide
