#include "analysis/PointSamples.hpp"

#include <cmath>
#include <limits>

namespace rockslide {

PointSample samplePoint(double x, double y, const Raster& maxSpeed, const std::vector<Raster>& speedFields,
                        const std::vector<double>& snapshotTime, double movingSpeed, const Raster* deposit) {
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    PointSample s;
    s.arrivalS = s.maxSpeedMS = s.depositThicknessM = nan;
    const int c = static_cast<int>(std::floor((x - maxSpeed.originX()) / maxSpeed.cellSize()));
    const int r = static_cast<int>(std::floor((maxSpeed.originY() - y) / maxSpeed.cellSize()));
    if (c < 0 || r < 0 || c >= maxSpeed.cols() || r >= maxSpeed.rows()) return s;
    s.onGrid = true;
    s.maxSpeedMS = maxSpeed.at(c, r);
    if (deposit) s.depositThicknessM = deposit->at(c, r);
    for (std::size_t k = 0; k < speedFields.size() && k < snapshotTime.size(); ++k) {
        const double v = speedFields[k].at(c, r);
        s.speedMS.push_back(v);
        if (std::isnan(s.arrivalS) && v >= movingSpeed) s.arrivalS = snapshotTime[k];
    }
    return s;
}

}  // namespace rockslide
