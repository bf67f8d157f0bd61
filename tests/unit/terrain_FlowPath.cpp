// The derived flow path (terrain/FlowPath.hpp): Priority-Flood+epsilon fills a pit to its spill
// level and leaves every inner cell a strictly lower neighbour; the steepest descent on a plane
// runs straight down its fall line; the smoothing keeps the ends.
#include <gtest/gtest.h>

#include <cmath>

#include "terrain/FlowPath.hpp"

using namespace rockslide;

namespace {

// A bowl: a plane falling 1 m per cell to the east with a pit 5 m deep at (10, 10).
Raster bowl() {
    Raster z(21, 21, 0.0, 21.0, 1.0);
    for (int r = 0; r < 21; ++r)
        for (int c = 0; c < 21; ++c) z.at(c, r) = 100.0 - c - 5.0 * std::exp(-((c - 10) * (c - 10) + (r - 10) * (r - 10)) / 4.0);
    return z;
}

}  // namespace

TEST(FlowPath, FillRaisesThePitToItsSpillLevelAndNothingElse) {
    const Raster z = bowl();
    const Raster f = fillDepressions(z);
    // The pit's floor is raised to at least its spill point, the lowest rim cell it drains over;
    // cells that drain freely (far from the pit) keep their elevation exactly.
    EXPECT_GE(f.at(10, 10), z.at(11, 10) - 1e-9);
    EXPECT_LT(f.at(10, 10), z.at(10, 10) + 5.0);
    EXPECT_EQ(f.at(3, 3), z.at(3, 3));
    EXPECT_EQ(f.at(18, 2), z.at(18, 2));
    for (int r = 0; r < 21; ++r)
        for (int c = 0; c < 21; ++c) EXPECT_GE(f.at(c, r), z.at(c, r));
    // Every inner cell has a strictly lower neighbour: water leaves every cell.
    for (int r = 1; r < 20; ++r)
        for (int c = 1; c < 20; ++c) {
            bool lower = false;
            for (int dr = -1; dr <= 1; ++dr)
                for (int dc = -1; dc <= 1; ++dc) lower = lower || f.at(c + dc, r + dr) < f.at(c, r);
            EXPECT_TRUE(lower) << "cell " << c << ", " << r;
        }
}

TEST(FlowPath, SteepestDescentFollowsTheFallLineToTheEdge) {
    // A plane falling towards the south-east at 45 deg azimuth 135: the D8 walk goes diagonally.
    Raster z(30, 30, 0.0, 30.0, 1.0);
    for (int r = 0; r < 30; ++r)
        for (int c = 0; c < 30; ++c) z.at(c, r) = 100.0 - c - r;
    const auto path = steepestDescentPath(fillDepressions(z), {5.5, 24.5});
    ASSERT_GE(path.size(), 2u);
    EXPECT_DOUBLE_EQ(path.front()[0], 5.5);
    for (std::size_t k = 1; k < path.size(); ++k) {
        EXPECT_DOUBLE_EQ(path[k][0] - path[k - 1][0], 1.0);   // east
        EXPECT_DOUBLE_EQ(path[k][1] - path[k - 1][1], -1.0);  // south
    }
    // It ends on the border (row 29 is the southern one: y = 0.5).
    EXPECT_DOUBLE_EQ(path.back()[1], 0.5);
    EXPECT_THROW(steepestDescentPath(z, {-1.0, 5.0}), std::invalid_argument);
}

TEST(FlowPath, DescentCrossesAFilledPitInsteadOfStoppingInIt) {
    const Raster f = fillDepressions(bowl());
    const auto path = steepestDescentPath(f, {5.5, 10.5});
    // Through the pit and on east to the border.
    EXPECT_DOUBLE_EQ(path.back()[0], 20.5);
    bool crossed = false;
    for (const auto& q : path) crossed = crossed || (q[0] == 10.5 && std::abs(q[1] - 10.5) <= 1.0);
    EXPECT_TRUE(crossed);
}

TEST(FlowPath, SmoothingKeepsTheEndsAndFlattensTheZigzag) {
    std::vector<Point2> zig;
    for (int k = 0; k <= 40; ++k) zig.push_back({static_cast<double>(k), (k % 2) ? 1.0 : 0.0});
    const auto s = smoothPath(zig, 3, 0.5);
    EXPECT_EQ(s.front(), zig.front());
    EXPECT_EQ(s.back(), zig.back());
    EXPECT_LT(s.size(), zig.size() / 4);  // the zigzag's 41 vertices become a few
    for (std::size_t k = 1; k + 1 < s.size(); ++k) EXPECT_NEAR(s[k][1], 0.5, 0.2);
}
