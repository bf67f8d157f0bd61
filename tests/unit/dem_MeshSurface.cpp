// MeshSurface: the wall mesh read as a height field, and lifting centres that start below it.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem/MeshSurface.hpp"
#include "tests/support/GridMesh.hpp"

using namespace rockslide::dem;

namespace {

// A tilted plane z = 0.5 x + 0.2 y + 10 over [0, 40] x [0, 30], as a grid of triangles.
WallMesh tiltedPlane() {
    return rockslide::testing::gridMesh(
        8, 6, [](int i, int j) { return Vec3(5.0 * i, 5.0 * j, 0.5 * 5.0 * i + 0.2 * 5.0 * j + 10.0); });
}

}  // namespace

TEST(MeshSurface, HeightIsThePlaneInsideAndNanOutside) {
    const WallMesh m = tiltedPlane();
    const MeshSurface s(m);
    for (double x : {0.0, 3.3, 17.5, 25.0, 39.9})
        for (double y : {0.0, 1.7, 12.5, 29.99}) EXPECT_NEAR(s.heightAt(x, y), 0.5 * x + 0.2 * y + 10.0, 1e-9) << x << ", " << y;
    EXPECT_TRUE(std::isnan(s.heightAt(-1.0, 5.0)));
    EXPECT_TRUE(std::isnan(s.heightAt(10.0, 31.0)));
    EXPECT_NEAR(s.clearance(Vec3(10.0, 10.0, 20.0), 1.5), 20.0 - 17.0 - 1.5, 1e-9);
}

TEST(MeshSurface, LiftsOnlyCentresBelowTheSurface) {
    const WallMesh m = tiltedPlane();
    const MeshSurface s(m);
    std::vector<Vec3> c = {Vec3(10, 10, 15.0),   // centre 2 m below (h = 17)
                           Vec3(10, 10, 17.5),   // centre above, sphere cutting the surface: kept
                           Vec3(20, 5, 30.0),    // well above
                           Vec3(-5, 5, 0.0)};    // off the mesh: kept
    const std::vector<double> r = {1.0, 1.0, 1.0, 1.0};
    const std::vector<Vec3> before = c;
    EXPECT_EQ(s.liftCentresAbove(c, r, 0.25), 1u);
    EXPECT_NEAR(c[0].z(), 17.0 + 1.0 + 0.25, 1e-9);
    EXPECT_EQ(c[0].x(), before[0].x());
    for (int i = 1; i < 4; ++i) EXPECT_EQ(c[i], before[i]) << i;
}
