// Friction that varies in space (Simulation::setWallFriction, one mu per wall triangle: what
// a friction map gives). A sphere with its rotation locked (a sliding block) launched at U0
// on a horizontal triangulated floor runs from a zone of mu1 (x < x1) into one of mu2 and
// stops where the work of friction has taken its kinetic energy:
//   U1^2 = U0^2 - 2 g mu1 x1,  stop at  x1 + U1^2 / (2 g mu2)
// (and at U0^2 / (2 g mu1) if it stops in the first zone). Within 1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "dem/Simulation.hpp"
#include "tests/support/GridMesh.hpp"

using namespace rockslide::dem;

namespace {

constexpr double kG = 9.81, kR = 0.5, kRho = 2500.0;

// The floor z = 0, x in [-2, 40], y in [-2, 2], squares of side h, two triangles each.
WallMesh floorMesh(double h) {
    const int nx = static_cast<int>(std::lround(42.0 / h)), ny = static_cast<int>(std::lround(4.0 / h));
    return rockslide::testing::gridMesh(nx, ny, [&](int i, int j) { return Vec3(-2.0 + i * h, -2.0 + j * h, 0.0); });
}

// The stopping distance of the block from x = 0 at u0, zone boundary at x1.
double stopDistance(double u0, double mu1, double mu2, double x1, bool map = true) {
    SimulationSettings set;
    set.timestep = 5e-5;
    set.guardInterval = 0;
    Simulation sim(set);
    const double kn = 1e9;
    const double muMaterial = 0.9;  // overridden everywhere by the map
    // The normal dashpot as in the runs; no tangential one: while the contact sticks (the last
    // ~0.2 m/s here) its force c_t v_t is not capped at the Coulomb limit, and it is friction
    // alone that is tested.
    ContactLaw wall = ContactLaw::linear(kn, kn, muMaterial, 0.3);
    wall.shearDamping = false;
    sim.setContactLaw(0, 0, ContactLaw::linear(kn, kn, 0.5, 0.3));
    sim.setContactLaw(0, 1, wall);
    const WallMesh mesh = floorMesh(0.5);
    std::vector<double> mu(mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tv = mesh.triangles[t];
        const double cx = (mesh.vertices[tv[0]].x() + mesh.vertices[tv[1]].x() + mesh.vertices[tv[2]].x()) / 3.0;
        mu[t] = cx < x1 ? mu1 : mu2;
    }
    sim.setWallMesh(mesh);
    sim.setSurfaceMaterial(0, 1);
    if (map) sim.setWallFriction(mu);
    const double m = 4.0 / 3.0 * std::numbers::pi * kR * kR * kR * kRho;
    const double delta0 = m * kG / kn;
    sim.addParticle(Vec3(0.0, 0.1, kR - delta0), kR, kRho);
    sim.setRotationLocked(0, true);
    sim.velocities()[0] = Vec3(u0, 0.0, 0.0);
    sim.run(400000, [](Simulation& s) { return s.velocities()[0].norm() > 1e-5; }, 20);
    return sim.positions()[0].x();
}

}  // namespace

TEST(FrictionMap, SlidingBlockStopsAtTheAnalyticDistance) {
    const double u0 = 8.0, x1 = 10.0;  // a grid line of the mesh: the zones meet at triangle edges
    struct Case {
        double mu1, mu2;
    };
    for (const Case c : {Case{0.2, 0.12}, Case{0.12, 0.3}}) {
        const double u1sq = u0 * u0 - 2.0 * kG * c.mu1 * x1;
        ASSERT_GT(u1sq, 0.0);
        const double expected = x1 + u1sq / (2.0 * kG * c.mu2);
        const double got = stopDistance(u0, c.mu1, c.mu2, x1);
        std::printf("mu1 %.2f -> mu2 %.2f at x = %.2f m: stops at %.4f m (analytic %.4f m, error %.3f %%)\n", c.mu1,
                    c.mu2, x1, got, expected, 100.0 * (got / expected - 1.0));
        EXPECT_NEAR(got / expected, 1.0, 0.01);
    }
    // Without the map: the material's mu everywhere.
    const double plain = stopDistance(u0, 0.2, 0.12, x1, false);
    EXPECT_NEAR(plain / (u0 * u0 / (2.0 * kG * 0.9)), 1.0, 0.01);
}

TEST(FrictionMap, RejectsAMapOfTheWrongSizeOrANegativeFriction) {
    Simulation sim;
    sim.setContactLaw(0, 0, ContactLaw::linear(1e8, 1e8, 0.5, 0.5));
    sim.setContactLaw(0, 1, ContactLaw::linear(1e8, 1e8, 0.5, 0.5));
    const WallMesh mesh = floorMesh(1.0);
    sim.setWallMesh(mesh);
    sim.setSurfaceMaterial(0, 1);
    sim.addParticle(Vec3(0, 0, 1), 0.5, 2500.0);
    sim.setWallFriction(std::vector<double>(mesh.triangles.size() - 1, 0.2));
    EXPECT_THROW(sim.run(1), std::exception);
    std::vector<double> mu(mesh.triangles.size(), 0.2);
    mu[3] = -0.1;
    sim.setWallFriction(mu);
    EXPECT_THROW(sim.run(1), std::exception);
    mu[3] = 0.1;
    sim.setWallFriction(mu);
    EXPECT_NO_THROW(sim.run(1));
}
