// Sphere-triangle contacts: a sphere pressed onto a flat mesh at a face, a shared edge and a
// shared vertex feels exactly the force it feels on an analytic plane (one contact, not two or
// six); on a convex ridge it touches the ridge edge once; in a concave valley both faces.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "dem/Simulation.hpp"

using namespace rockslide::dem;

namespace {

constexpr double kR = 0.1, kKn = 1e6, kDelta = 1e-3;

// A flat fan: a regular hexagon of 6 triangles around the origin, plus a ring.
WallMesh flatFan() {
    WallMesh m;
    m.vertices.emplace_back(0, 0, 0);
    for (int k = 0; k < 6; ++k) {
        const double a = k * std::numbers::pi / 3.0;
        m.vertices.emplace_back(std::cos(a), std::sin(a), 0.0);
    }
    for (int k = 0; k < 6; ++k) {
        m.triangles.push_back({0, 1 + k, 1 + (k + 1) % 6});
        m.surfaceIds.push_back(0);
    }
    return m;
}

// Two faces meeting along the y axis at slope +-alpha (ridge if convex, valley if not).
WallMesh roof(double alpha, bool convex) {
    WallMesh m;
    const double z = (convex ? -1.0 : 1.0) * std::tan(alpha);
    m.vertices = {Vec3(0, -1, 0), Vec3(0, 1, 0), Vec3(-1, -1, z), Vec3(-1, 1, z), Vec3(1, -1, z), Vec3(1, 1, z)};
    m.triangles = {{0, 1, 3}, {0, 3, 2}, {0, 4, 5}, {0, 5, 1}};
    m.surfaceIds = {0, 0, 0, 0};
    return m;
}

// Contact force on a fixed sphere at `centre` after one step (gravity off).
Vec3 forceOn(const WallMesh* mesh, const Vec3& centre, bool plane = false) {
    SimulationSettings s;
    s.gravity = Vec3::Zero();
    s.timestep = 1e-5;
    Simulation sim(s);
    const ContactLaw law = ContactLaw::linear(kKn, kKn, 0.5);
    sim.setContactLaw(0, 0, law);
    sim.setContactLaw(0, 1, law);
    if (mesh) {
        sim.setWallMesh(*mesh);
        sim.setSurfaceMaterial(0, 1);
    }
    if (plane) sim.addPlane(Vec3::Zero(), Vec3(0, 0, 1), 1);
    sim.addParticle(centre, kR, 2500);
    sim.setFixed(0, true);
    sim.run(1);
    return sim.forces()[0];
}

}  // namespace

TEST(MeshContacts, SharedEdgeAndVertexFeelThePlaneForce) {
    const WallMesh fan = flatFan();
    const double h = kR - kDelta;
    const Vec3 onPlane = forceOn(nullptr, Vec3(0.3, 0.1, h), true);
    ASSERT_NEAR(onPlane.z(), kKn * kDelta, 1e-9 * kKn * kDelta);
    const double a = std::numbers::pi / 3.0;
    struct Case { const char* name; Vec3 at; };
    for (const Case& c : {Case{"face", Vec3(0.4, 0.15, h)},
                          Case{"shared edge", Vec3(0.5, 0.0, h)},
                          Case{"shared edge (60 deg)", Vec3(0.5 * std::cos(a), 0.5 * std::sin(a), h)},
                          Case{"shared vertex (6 triangles)", Vec3(0.0, 0.0, h)},
                          Case{"near the vertex", Vec3(1e-9, -2e-9, h)}}) {
        const Vec3 f = forceOn(&fan, c.at);
        EXPECT_NEAR(f.z(), onPlane.z(), 1e-9 * onPlane.z()) << c.name;
        EXPECT_NEAR(f.x(), 0.0, 1e-9 * onPlane.z()) << c.name;
        EXPECT_NEAR(f.y(), 0.0, 1e-9 * onPlane.z()) << c.name;
    }
}

TEST(MeshContacts, ConvexRidgeOnceConcaveValleyTwice) {
    const double alpha = 10.0 * std::numbers::pi / 180.0;
    // Convex ridge: the sphere above the ridge line touches the edge only (one contact).
    const WallMesh convex = roof(alpha, true);
    const Vec3 ridge = forceOn(&convex, Vec3(0, 0.2, kR - kDelta));
    EXPECT_NEAR(ridge.z(), kKn * kDelta, 1e-9 * kKn * kDelta);
    EXPECT_NEAR(ridge.x(), 0.0, 1e-9 * kKn * kDelta);
    // Concave valley: two genuine face contacts, symmetric; each overlap is
    // r - h cos(alpha) for a centre at height h above the valley line.
    const double hgt = (kR - kDelta) / std::cos(alpha);
    const WallMesh valley = roof(alpha, false);
    const Vec3 v = forceOn(&valley, Vec3(0, 0.2, hgt));
    const double each = kKn * (kR - hgt * std::cos(alpha));
    EXPECT_NEAR(v.z(), 2.0 * each * std::cos(alpha), 1e-9 * each);
    EXPECT_NEAR(v.x(), 0.0, 1e-9 * each);
}
