// Raster sampling, plane fits, slope / aspect / hillshade against analytic values.
#include <gtest/gtest.h>

#include <cmath>

#include "terrain/Polyline.hpp"
#include "terrain/Raster.hpp"
#include "terrain/TerrainAnalysis.hpp"

using namespace rockslide;

namespace {
// A plane dipping `dip` deg toward azimuth `az`, 30 m cells.
Raster tiltedPlane(double dip, double az) {
    Raster r(30, 20, 1000.0, 2000.0, 30.0);
    Point2 d = directionOfAzimuth(az);
    double g = std::tan(dip * M_PI / 180);
    for (int row = 0; row < r.rows(); ++row)
        for (int c = 0; c < r.cols(); ++c)
            r.at(c, row) = 500.0 - g * (d[0] * r.cellCenterX(c) + d[1] * r.cellCenterY(row) - 3000.0);
    return r;
}
}  // namespace

TEST(TerrainAnalysis, BilinearSampleIsExactOnPlanesAndClampsAtEdges) {
    Raster r = tiltedPlane(20, 135);
    EXPECT_NEAR(r.sample(r.cellCenterX(3), r.cellCenterY(4)), r.at(3, 4), 1e-9);
    double x = r.cellCenterX(5) + 7.0, y = r.cellCenterY(8) - 11.0;
    double expected = 0.25 * (r.at(5, 8) + r.at(6, 8) + r.at(5, 9) + r.at(6, 9));
    EXPECT_NEAR(r.sample(r.cellCenterX(5) + 15, r.cellCenterY(8) - 15), expected, 1e-9);
    EXPECT_TRUE(std::isfinite(r.sample(x, y)));
    EXPECT_NEAR(r.sample(r.minX() - 100, r.maxY() + 100), r.at(0, 0), 1e-9);  // clamped
    EXPECT_EQ(r.likeThis(3.0).at(2, 2), 3.0);
}

TEST(TerrainAnalysis, PlaneFitSlopeAspectHillshade) {
    for (auto [dip, az] : {std::pair{32.0, 320.0}, std::pair{10.0, 45.0}, std::pair{45.0, 180.0}}) {
        Raster r = tiltedPlane(dip, az);
        PlaneFit f = fitPlane(r, r.likeThis(1.0));
        EXPECT_NEAR(f.dipDeg, dip, 1e-9);
        EXPECT_NEAR(f.dipAzimuthDeg, az, 1e-7);
        EXPECT_NEAR(slopeDegrees(r).at(10, 10), dip, 1e-9);
        EXPECT_NEAR(aspectDegrees(r).at(10, 10), az, 1e-7);
    }
    // Hillshade (Burrough & McDonnell): 1 + 254 * [cos(zenith) cos(slope) + sin(zenith) sin(slope) cos(az_sun - aspect)].
    // A slope facing the sun at slope = zenith is lit fully; flat ground gets cos(zenith).
    Raster facing = tiltedPlane(45, 135);  // faces 135 deg... the sun at 315 deg lights slopes facing 315
    Raster lit = tiltedPlane(45, 315);
    EXPECT_NEAR(hillshade(lit, 315, 45).at(10, 10), 255.0, 1e-6);
    EXPECT_NEAR(hillshade(facing, 315, 45).at(10, 10), 1.0, 1e-6);  // cos(90 deg) = 0 -> darkest
    Raster flat(10, 10, 0, 0, 30, 100.0);
    EXPECT_NEAR(hillshade(flat, 315, 45).at(5, 5), 1 + 254 * std::cos(M_PI / 4), 1e-6);
}

TEST(TerrainAnalysis, PolylineArcLengthAndProjection) {
    Polyline p({{0, 0}, {100, 0}, {100, 50}});
    EXPECT_DOUBLE_EQ(p.length(), 150.0);
    auto q = p.pointAt(120);
    EXPECT_DOUBLE_EQ(q[0], 100.0);
    EXPECT_DOUBLE_EQ(q[1], 20.0);
    auto pr = p.project({50, 10});
    EXPECT_DOUBLE_EQ(pr.s, 50.0);
    EXPECT_DOUBLE_EQ(pr.distance, 10.0);
    // A bent path: (120, 25) projects onto the second leg at s = 125.
    EXPECT_DOUBLE_EQ(p.project({120, 25}).s, 125.0);
    // Past the end: clamped to the last vertex, or (openEnd) on along the last segment.
    EXPECT_DOUBLE_EQ(p.project({100, 90}).s, 150.0);
    EXPECT_DOUBLE_EQ(p.project({100, 90}).distance, 40.0);
    EXPECT_DOUBLE_EQ(p.project({100, 90}, true).s, 190.0);
    EXPECT_DOUBLE_EQ(p.project({100, 90}, true).distance, 0.0);
    EXPECT_DOUBLE_EQ(p.project({-30, 0}, true).s, 0.0);  // the start stays closed
    EXPECT_NEAR(azimuthDeg({0, 0}, {-1, 1}), 315.0, 1e-12);
    EXPECT_NEAR(polygonArea({{0, 0}, {2, 0}, {2, 3}, {0, 3}}), 6.0, 1e-12);
    EXPECT_TRUE(pointInPolygon({1, 1}, {{0, 0}, {2, 0}, {2, 3}, {0, 3}}));
    EXPECT_FALSE(pointInPolygon({3, 1}, {{0, 0}, {2, 0}, {2, 3}, {0, 3}}));
}
