#pragma once
// The flow at a point of the map, from the analyse stage's per-snapshot speed grids: when it
// arrived, how fast it went, how much was left there, and its speed at every snapshot. The one
// sampler of the site's monitoring points (metrics.json, point_series.csv) and of an
// observation's point records (comparison.json).
#include <vector>

#include "terrain/Raster.hpp"

namespace rockslide {

struct PointSample {
    bool onGrid = false;              // the point lies in the grids; otherwise everything is NaN
    double arrivalS = 0;              // first snapshot with debris at movingSpeed or faster; NaN: never
    double maxSpeedMS = 0;            // the run's peak speed in the point's cell, m/s
    double depositThicknessM = 0;     // the deposit's bulk thickness there, m (NaN without a deposit grid)
    std::vector<double> speedMS;      // the cell's speed at each snapshot, m/s
};

// Samples the DEM cell holding (x, y) (CRS). `speedFields[k]` is the speed grid of snapshot k at
// `snapshotTime[k]`; `maxSpeed` the run's peak; `deposit` the deposit thickness (may be null).
PointSample samplePoint(double x, double y, const Raster& maxSpeed, const std::vector<Raster>& speedFields,
                        const std::vector<double>& snapshotTime, double movingSpeed, const Raster* deposit = nullptr);

}  // namespace rockslide
