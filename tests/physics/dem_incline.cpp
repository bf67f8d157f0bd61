// A sphere on a 20-degree incline: rolling without slip a = 5/7 g sin(theta); sliding with
// rotation locked a = g (sin(theta) - mu cos(theta)). On an analytic plane and on a
// triangulated incline whose edges and vertices the sphere rolls across (same force as on the
// plane: no double counting, no jolt at triangle borders).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "dem/Simulation.hpp"
#include "tests/support/GridMesh.hpp"

using namespace rockslide::dem;

namespace {

constexpr double kTheta = 20.0 * std::numbers::pi / 180.0;
constexpr double kR = 0.05, kRho = 2500.0, kG = 9.81;

// Triangulated incline z = -tan(theta) x, squares of side h split along a diagonal.
// Alternate diagonals: vertices of degree 4 and 8.
WallMesh inclineMesh(double h) {
    const int nx = static_cast<int>(std::ceil(3.0 / h)), ny = static_cast<int>(std::ceil(0.6 / h));
    return rockslide::testing::gridMesh(nx, ny, [&](int i, int j) {
        const double x = -0.5 + i * h, y = -0.3 + j * h;
        return Vec3(x, y, -std::tan(kTheta) * x);
    }, true);
}

struct Result {
    double acceleration;      // fitted downslope acceleration
    double maxNormalError;    // max |Fn - m g cos| / (m g cos) after settling
    double maxShearError;     // max |Ft - mean Ft| / (m g sin) after settling
};

Result runIncline(bool mesh, bool locked, double mu, double y0) {
    SimulationSettings set;
    set.timestep = 2e-5;
    set.guardInterval = 0;
    Simulation sim(set);
    const double kn = 1e7;
    ContactLaw law = ContactLaw::linear(kn, kn, mu, 0.3);
    sim.setContactLaw(0, 0, law);
    sim.setContactLaw(0, 1, law);
    const Vec3 n(std::sin(kTheta), 0, std::cos(kTheta));
    const Vec3 down(std::cos(kTheta), 0, -std::sin(kTheta));
    if (mesh) {
        sim.setWallMesh(inclineMesh(0.07));
        sim.setSurfaceMaterial(0, 1);
    } else {
        sim.addPlane(Vec3::Zero(), n, 1);
    }
    const double m = 4.0 / 3.0 * std::numbers::pi * kR * kR * kR * kRho;
    const double delta0 = m * kG * std::cos(kTheta) / kn;
    const Vec3 start = Vec3(0.0, y0, 0.0) + (kR - delta0) * n;
    sim.addParticle(start, kR, kRho);
    if (locked) sim.setRotationLocked(0, true);
    std::vector<double> ts, ss;
    Result res{0.0, 0.0, 0.0};
    std::vector<double> fts;
    const double fnExpected = m * kG * std::cos(kTheta);
    sim.run(50000, [&](Simulation& s) {
        const double t = s.time();
        if (t < 0.1) return true;
        ts.push_back(t);
        ss.push_back((s.positions()[0] - start).dot(down));
        const Vec3 contact = s.forces()[0] - m * s.settings().gravity;
        res.maxNormalError = std::max(res.maxNormalError, std::abs(contact.dot(n) - fnExpected) / fnExpected);
        fts.push_back(contact.dot(down));
        return true;
    }, 10);
    // Least-squares fit s = c0 + c1 t + c2 t^2.
    Eigen::MatrixXd a(ts.size(), 3);
    Eigen::VectorXd b(ts.size());
    for (std::size_t k = 0; k < ts.size(); ++k) {
        a(k, 0) = 1.0;
        a(k, 1) = ts[k];
        a(k, 2) = ts[k] * ts[k];
        b(k) = ss[k];
    }
    const Eigen::Vector3d c = a.colPivHouseholderQr().solve(b);
    res.acceleration = 2.0 * c(2);
    double mean = 0.0;
    for (double f : fts) mean += f;
    mean /= static_cast<double>(fts.size());
    for (double f : fts) res.maxShearError = std::max(res.maxShearError, std::abs(f - mean) / (m * kG * std::sin(kTheta)));
    return res;
}

}  // namespace

TEST(Incline, RollingSphereOnPlaneAndMesh) {
    const double expected = 5.0 / 7.0 * kG * std::sin(kTheta);
    // On the plane; on the mesh along a line of edges and vertices (y0 = 0.05 is a grid line
    // of the 0.07 m mesh starting at -0.3 + 5 h), and across diagonals (generic y0).
    struct Case { bool mesh; double y0; const char* name; };
    for (const Case& c : {Case{false, 0.0, "plane"}, Case{true, -0.3 + 5 * 0.07, "mesh, along edges/vertices"},
                          Case{true, 0.0123, "mesh, across diagonals"}}) {
        const Result r = runIncline(c.mesh, false, 0.5, c.y0);
        std::printf("rolling %s: a = %.6f (theory %.6f, error %.3f %%), max |Fn| error %.2e, max Ft deviation %.2e\n",
                    c.name, r.acceleration, expected, 100 * (r.acceleration / expected - 1), r.maxNormalError,
                    r.maxShearError);
        EXPECT_NEAR(r.acceleration / expected, 1.0, 0.005) << c.name;
        EXPECT_LT(r.maxNormalError, 1e-3) << c.name << ": normal force jumps (double counting?)";
        EXPECT_LT(r.maxShearError, 0.01) << c.name << ": friction force jolts at triangle borders";
    }
}

TEST(Incline, SlidingSphereWithRotationLocked) {
    const double mu = 0.2;
    const double expected = kG * (std::sin(kTheta) - mu * std::cos(kTheta));
    for (bool mesh : {false, true}) {
        const Result r = runIncline(mesh, true, mu, mesh ? -0.3 + 5 * 0.07 : 0.0);
        std::printf("sliding %s: a = %.6f (theory %.6f, error %.3f %%)\n", mesh ? "mesh" : "plane",
                    r.acceleration, expected, 100 * (r.acceleration / expected - 1));
        EXPECT_NEAR(r.acceleration / expected, 1.0, 0.005);
        EXPECT_LT(r.maxNormalError, 1e-3);
    }
}
