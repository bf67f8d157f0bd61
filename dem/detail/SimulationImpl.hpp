#pragma once
// Private state of Simulation: neighbour lists, contact histories, wall topology, compiled
// contact laws. Not part of the public API.
#include <array>
#include <cstdint>
#include <vector>

#include "dem/Simulation.hpp"

namespace rockslide::dem {

// A contact law reduced to the coefficients the kernels use.
//  Normal elastic force: linear  Fe = kn delta;  Hertz  Fe = kh sqrt(delta) delta,
//  kh = 4/3 E* sqrt(R*). Damping coefficient c = cSqrt sqrt(m* k) + cMass m*, where k is kn
//  (linear) or the tangent stiffness S_n = 2 E* sqrt(R* delta) (Hertz); likewise for shear.
struct CompiledLaw {
    bool hertz = false;
    double kn = 0.0, ks = 0.0;  // linear
    double eStar = 0.0, gStar = 0.0;
    double mu = 0.0;
    double cSqrtN = 0.0, cMassN = 0.0;
    double cSqrtT = 0.0, cMassT = 0.0;
    double muR = 0.0;  // rolling resistance coefficient (0 = free rolling)
};

// Which part of a triangle is closest to a point.
enum class TriFeature : std::uint8_t { Face, Edge0, Edge1, Edge2, Vertex0, Vertex1, Vertex2 };

// Wall topology derived from the mesh once.
struct MeshTopology {
    std::vector<Vec3> normal;                              // per triangle, unit
    std::vector<std::array<std::int32_t, 3>> edgeId;       // per triangle: edge k = (v_k, v_k+1)
    std::vector<std::array<Vec3, 3>> edgeOutward;          // in-plane outward normal of edge k
    std::vector<std::int32_t> edgeTriStart, edgeTri;       // edge -> adjacent triangles (CSR)
    std::vector<std::int32_t> edgeSide;                    // matching local edge index k
    std::vector<std::int32_t> vertexEdgeStart;             // vertex -> incident edge directions
    std::vector<Vec3> vertexEdgeDir;                       // unit, from the vertex outward
    std::vector<std::int32_t> triMaterial;                 // resolved per triangle
    // Hashed grid over triangles: sorted (cell key, triangle).
    double cell = 1.0;
    Vec3 origin = Vec3::Zero();
    std::vector<std::pair<std::int64_t, std::int32_t>> cells;
};

struct Plane {
    Vec3 point, normal;
    std::int32_t material;
};

constexpr int kWallSlots = 4;  // wall contacts with tangential history per particle

struct Simulation::Impl {
    // Contact laws, indexed by material pair (materials and wall materials share ids).
    std::vector<ContactLaw> laws;
    std::vector<std::uint8_t> lawSet;
    std::int32_t nMaterials = 0;
    std::vector<CompiledLaw> compiled;  // same indexing, valid after prepare()
    std::vector<std::int32_t> surfaceMaterial;  // index = surface id, -1 unset
    std::vector<Plane> planes;
    MeshTopology topo;
    bool prepared = false;
    double dt = 0.0;

    // Neighbour list: a FULL list (each pair appears as (i, j) and (j, i), j ascending per i),
    // so one pass per particle computes its forces with no reduction and no write to another
    // particle. Both copies of a pair are evaluated with mirrored arithmetic (x_j - x_i is the
    // exact negation of x_i - x_j, + and * commute exactly in IEEE 754), so the two forces are
    // exact negatives and the two shear histories stay exact negatives of each other:
    // Newton's third law holds bit for bit, results are independent of the thread count.
    bool listsValid = false;
    double skin = 0.0;
    std::vector<Vec3> xRef;  // positions at the last build
    std::vector<std::int32_t> pairStart, pairJ;
    std::vector<std::uint16_t> pairLaw;
    std::vector<Vec3> pairShear;  // incremental shear force on i (history)
    std::vector<std::uint8_t> pairTouch;
    // What the pair kernel reads of a neighbour, packed in one 96-byte record (position,
    // radius, velocity, mass, angular velocity): one or two cache lines per neighbour instead
    // of five arrays. Refreshed from the public arrays at each force evaluation.
    struct Packed {
        double x, y, z, r, vx, vy, vz, m, wx, wy, wz, pad;
    };
    std::vector<Packed> packed;

    // Wall candidates (CSR per particle) and history slots.
    std::vector<std::int32_t> wallStart, wallTri;
    std::vector<Vec3> slotNormal, slotShear;  // N * kWallSlots
    std::vector<double> slotEnergy;           // elastic energy of each wall contact
    std::vector<std::uint8_t> slotCount;      // active slots per particle

    // Energy tallies (sums over fixed blocks, so independent of the thread count).
    double dissFriction = 0.0, dissDamping = 0.0;
    std::vector<double> blockFriction, blockDamping;
    bool forcesValid = false;

    // Neighbour-pair search grid (particles), rebuilt with the lists.
    std::vector<std::int32_t> cellStart, cellParticles;

    // Rebuilds the neighbour and wall candidate lists if invalid (SimulationNeighbours.cpp).
    void ensureLists(Simulation& sim, int nt);
    // Zeroes forces and torques, adds gravity, contacts, walls, modules, local damping.
    // stepDt: the time since the last evaluation (shear increments, dissipation); 0 at start.
    void computeForces(Simulation& sim, int nt, double stepDt);
    template <bool Hertz, bool Mixed>
    void forcePass(Simulation& sim, int nt, double dt);
    double elasticEnergy(const Simulation& sim) const;
};

namespace detail {
void buildTopology(const WallMesh& mesh, MeshTopology& topo);
void buildTriangleGrid(const WallMesh& mesh, MeshTopology& topo, double cell);
CompiledLaw compileLaw(const ContactLaw& law);
// Restitution of a head-on Hertz impact with the Tsuji-form dashpot of coefficient
// cSqrt (c = cSqrt sqrt(m* S_n)), and its inverse (SimulationLaws.cpp).
double hertzRestitution(double cSqrt);
double hertzDampingForRestitution(double e);
}  // namespace detail

}  // namespace rockslide::dem
