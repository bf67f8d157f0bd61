#pragma once
// Private state of Simulation: neighbour lists, contact histories, wall topology, compiled
// contact laws. Not part of the public API.
#include <omp.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <vector>

#include "dem/Simulation.hpp"
#include "dem/detail/BlockShare.hpp"
#include "dem/detail/ContactKernel.hpp"

namespace rockslide::dem {

// Which part of a triangle is closest to a point.
enum class TriFeature : std::uint8_t { Face, Edge0, Edge1, Edge2, Vertex0, Vertex1, Vertex2 };

// Wall topology derived from the mesh once.
struct MeshTopology {
    std::vector<Vec3> normal;                              // per triangle, unit
    std::vector<std::uint8_t> triDegenerate;               // zero area (normal is arbitrary)
    std::vector<std::array<std::int32_t, 3>> edgeId;       // per triangle: edge k = (v_k, v_k+1)
    std::vector<std::array<Vec3, 3>> edgeOutward;          // in-plane outward normal of edge k
    std::vector<std::int32_t> edgeTriStart, edgeTri;       // edge -> adjacent triangles (CSR)
    std::vector<std::int32_t> edgeSide;                    // matching local edge index k
    std::vector<std::int32_t> vertexEdgeStart;             // vertex -> incident edge directions
    std::vector<Vec3> vertexEdgeDir;                       // unit, from the vertex outward
    std::vector<std::int32_t> triMaterial;                 // resolved per triangle
    // Hashed grid over triangles: the triangles of each occupied cell (cellTris, grouped by
    // cell, ascending within a cell), found through an open-addressing table keyed by cell.
    double cell = 1.0;
    Vec3 origin = Vec3::Zero();
    struct CellSlot {
        std::int64_t key = -1;  // -1: empty (keys are >= 0)
        std::int32_t begin = 0, end = 0;
    };
    std::vector<CellSlot> cellTable;  // size a power of two
    std::vector<std::int32_t> cellTris;
    // Bounding sphere of each triangle (centroid, radius): a cheap rejection before the
    // closest-point test.
    std::vector<Vec3> triCentre;
    std::vector<double> triRadius;
    // The triangles of a cell: [begin, end) into cellTris (empty if none).
    void findCell(std::int64_t key, std::int32_t& begin, std::int32_t& end) const {
        begin = end = 0;
        if (cellTable.empty()) return;
        const std::size_t mask = cellTable.size() - 1;
        for (std::size_t h = (static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ull) >> 20 & mask;;
             h = (h + 1) & mask) {
            const CellSlot& slot = cellTable[h];
            if (slot.key == key) {
                begin = slot.begin;
                end = slot.end;
                return;
            }
            if (slot.key < 0) return;
        }
    }
};

struct Plane {
    Vec3 point, normal;
    std::int32_t material;
};

constexpr int kWallSlots = 4;  // wall contacts with tangential history per particle
constexpr std::int64_t kParticleBlock = 512;  // particles per block (energy tallies, partition)

struct Simulation::Impl {
    // Contact laws, indexed by material pair (materials and wall materials share ids).
    std::vector<ContactLaw> laws;
    std::vector<std::uint8_t> lawSet;
    std::int32_t nMaterials = 0;
    std::vector<CompiledLaw> compiled;  // same indexing, valid after prepare()
    std::vector<std::int32_t> surfaceMaterial;  // index = surface id, -1 unset
    std::vector<double> wallFriction;           // per triangle (setWallFriction), empty: none
    std::vector<Plane> planes;
    MeshTopology topo;
    bool prepared = false;
    double dt = 0.0;

    // The engine's order of the particles: a spatial sort, redrawn every reorderInterval steps
    // (SimulationSettings; LAMMPS sorts its atoms every 1,000 steps by default), so that
    // a block of particles is a compact piece of the flow and the threads' shares are slabs of
    // it (what two cores share is the particles along one cut, and the walls' work spreads over
    // every share). Every per-particle array of the engine below is indexed by place p in this
    // order: order[p] is the caller's particle index, placeOf[i] its place. The public arrays
    // keep the caller's indices (Simulation.hpp: indices are stable); `placed` holds the same
    // state in the engine's order while run() steps (positions and velocities in posr and
    // motion below), copied in at its start and after each callback (gather) and out before
    // modules, guards, callbacks and its end (scatter).
    // Which order the particles have changes the order of the sums, not what they sum.
    std::vector<std::int32_t> order, placeOf;
    struct Placed {
        std::vector<Vec3> f, t;
        std::vector<double> m, invM, invI;  // (radii: in posr)
        std::vector<std::int32_t> material;
        std::vector<std::uint8_t> flags;
    };
    Placed placed;
    // Public arrays -> placed (every field; a particle added since has the next free place).
    void gather(const Simulation& sim, int nt);
    // placed -> public arrays: positions, velocities, forces and torques (what a step changes).
    void scatter(Simulation& sim, int nt) const;
    // After the modules (scatter before them): the forces and torques they added to, back in.
    void gatherModuleForces(const Simulation& sim, int nt);
    // Redraws the order from the current positions (SimulationNeighbours.cpp) and moves every
    // per-particle array into it; fills listScratch.oldPlace (new place -> old place) for the
    // list build's carry-over of contact histories.
    // The lists are rebuilt after it. Only on steps that are multiples of the interval, with
    // cells of the largest diameter: which sums run in which order then depends on neither the
    // skin nor the thread count (a rebuild decided by the skin does not reorder).
    void reorder(int nt);
    bool reorderDue = false;  // at the next list build

    // Neighbour list: a HALF list (each pair once, as (i, j) with j > i, j ascending per i). A
    // force evaluation has two passes: (1) per block of particles, each pair's force and
    // torques are computed once, the first particle's share summed at once (after gravity,
    // before walls) and the second's appended to the link from this block to the second's;
    // (2) per block, each particle subtracts the shares of the links into its block, in
    // ascending source block, each link in the order its pairs were computed: in ascending
    // partner. Every sum runs in an order fixed by the lists and only its owner writes it, so
    // results are bit-identical for any number of threads, with no atomic sums and no
    // reduction; Newton's third law holds bit for bit. Which pairs a list holds beyond the
    // touching ones changes no sum (a pair not touching adds nothing), so neither does when
    // it is rebuilt.
    bool listsValid = false;
    double skin = 0.0;
    std::vector<Vec3> xRef;  // positions at the last build
    std::vector<std::int32_t> pairStart, pairJ;
    std::vector<std::int32_t> pairI;  // first particle of each slot (derived)
    std::vector<std::uint16_t> pairLaw;
    std::int32_t uniformPairLaw = -1;  // the law of every slot if they share one, else -1 (derived)
    // The sub-models of every slot's law (derived), unless they differ (pairModelsMixed).
    std::uint8_t pairNormal = 0, pairTangential = 0;
    bool pairModelsMixed = false;
    std::vector<Vec3> pairShear;  // incremental shear force on i (history)
    std::vector<std::uint8_t> pairTouch;
    // Links (derived from the list): link l carries the shares from one block to itself or a
    // later one. The links of source block b are blockLink[b] .. blockLink[b + 1] (ascending
    // target); those into target block B are targetLink[targetStart[B] .. targetStart[B + 1]]
    // (ascending source: B's own link last). Link l owns shares[linkStart[l] .. linkStart[l +
    // 1]), room for every slot of the list between its two blocks; pass 1 fills linkEnd[l] of
    // them (the touching pairs), pass 2 reads them. pairLink[k]: slot k's link;
    // linkSource[l], linkTarget[l]: link l's two blocks.
    using Share = detail::PairShare;
    std::vector<std::int32_t> pairLink, blockLink, linkStart, linkEnd, linkTarget, targetStart, targetLink;
    std::vector<std::int32_t> linkSource;
    std::vector<Share> shares;
    // Work partition of the particle blocks among threads for the force pass (threadBlock[t] ..
    // threadBlock[t+1] for thread t of splitThreads), balanced by its measured (else predicted)
    // cost and redrawn at each list build. The per-particle loops (integration, refresh),
    // whose cost is the same for every particle, split the blocks evenly (forParticles).
    // Each loop ends at a barrier, so each is balanced on its own, and a thread that finishes
    // its share first takes blocks from the other's (cores of a shared machine do not run at
    // the same speed); results depend on none of it.
    std::vector<std::int64_t> threadBlock;
    std::vector<std::pair<std::int64_t, std::int64_t>> partRanges;  // the force pass's parts (planPartition)
    int splitThreads = 0;
    // Measured seconds of the force pass per block since the last plan: the next plan
    // balances these (a clock only moves work between threads, never changes a result).
    std::vector<double> blockSeconds;
    // Per pair slot, constant while the list lives: effective mass m_i m_j / (m_i + m_j) and
    // radius r_i r_j / (r_i + r_j) (two divisions per contact saved; same operands, same bits).
    struct PairConst {
        double meff, rEff;
    };
    std::vector<PairConst> pairConst;
    // Per-thread scratch of the pair pass (touching slots, the filter's codes, the kernel's
    // results), kept between steps so the force evaluation allocates nothing once warm.
    struct alignas(64) TouchScratch {  // one cache line of its own per thread (resize writes it)
        std::vector<std::int32_t> k;
        std::vector<std::uint8_t> code;  // touchingPairs() of the block's list entries
        detail::PairBatch batch;
        detail::WallBatch walls;
        std::vector<std::int64_t> deferred;  // blocks whose finish waits for their links' sources
    };
    std::vector<TouchScratch> touchScratch;
    // Per block, the number of the force pass whose pass 1 of it is done (release): another
    // thread finishes a block once the blocks of its incoming links are (acquire).
    std::unique_ptr<std::atomic<std::uint32_t>[]> blockDone;
    std::int64_t blockDoneSize = 0;
    std::uint32_t passNumber = 0;
    // The engine's positions and velocities (in its order), in the two records the pair kernel
    // reads of a neighbour: position and radius (32 bytes, all a distance check needs, and most
    // list entries are not touching) and motion (velocity and angular velocity, 64 bytes, read
    // only for a contact).
    struct alignas(32) PosR {
        double x, y, z, r;
    };
    struct alignas(64) Motion {
        double vx, vy, vz, wx, wy, wz, pad0, pad1;
    };
    std::vector<PosR> posr;
    std::vector<Motion> motion;

    // Wall candidates (CSR per particle, ascending triangles) and history slots. A particle's
    // list holds the triangles within r + (1 + kWallRequery) skin of wallAt, where it was when
    // the list was made; a build queries again only the particles that have moved more than
    // kWallRequery skin since (ensureLists), and the list stays a superset of the triangles the
    // particle touches while it has moved no more than skin since the build (run()'s test).
    static constexpr double kWallRequery = 0.5;
    std::vector<std::int32_t> wallStart, wallTri;
    std::vector<Vec3> wallAt;  // NaN: query at the next build
    // Plane candidates per particle, built with the lists: bit p set if plane p was within
    // r + skin of the particle at the build (with at most kMaskPlanes planes; more: all).
    static constexpr std::size_t kMaskPlanes = 32;
    std::vector<std::uint32_t> planeMask;
    void buildPlaneMask(const Simulation& sim);
    std::vector<Vec3> slotNormal, slotShear;  // N * kWallSlots
    std::vector<double> slotEnergy;           // elastic energy of each wall contact
    std::vector<std::uint8_t> slotCount;      // active slots per particle

    // Energy tallies (sums over fixed blocks, so independent of the thread count).
    double dissFriction = 0.0, dissDamping = 0.0;
    std::vector<double> blockFriction, blockDamping;
    bool forcesValid = false;

    // Neighbour-pair search grid (particles), rebuilt with the lists.
    std::vector<std::int32_t> cellStart, cellParticles;
    // What a list build works in, kept between builds: the lists it replaces (their tangential
    // histories carry over), per-thread candidate buffers and the counting sorts' arrays.
    // Memory that is new to the process costs a page fault per 4 KiB the first time it is
    // written, and a list build that allocated afresh spent most of its time there.
    struct ListScratch {
        std::vector<std::int32_t> oldStart, oldJ, oldPlace, oldWallStart, oldWallTri;
        std::vector<Vec3> oldShear;
        std::vector<std::uint8_t> oldTouch;
        std::vector<std::vector<std::int32_t>> buffers;
        std::vector<std::int64_t> offset;
        std::vector<int> owner;
        std::vector<std::int32_t> cellOf, fill;
        std::vector<std::int32_t> newOrder, tmpInt;  // reorder()'s
        std::vector<Vec3> tmpVec3;
        std::vector<PosR> tmpPosR;
        std::vector<Motion> tmpMotion;
        std::vector<double> tmpDouble;
        std::vector<std::uint8_t> tmpByte;
    };
    ListScratch listScratch;

    // Rebuilds the neighbour and wall candidate lists if invalid (SimulationNeighbours.cpp).
    void ensureLists(Simulation& sim, int nt);
    // Derives pairI, pairConst, the links between blocks, the plane candidates and the
    // thread partition from pairStart/pairJ and xRef (after a list build or a checkpoint load).
    void deriveListData(const Simulation& sim, int nt);
    // The links between blocks (pairLink ... shares) from pairStart/pairJ (n particles).
    void deriveLinks(std::int64_t n, int nt);
    // Redraws threadBlock and partRanges for nt threads from the current lists and links.
    void planPartition(const Simulation& sim, int nt);
    // The sharing of the loops among threads: the force pass from threadBlock, the per-particle
    // loops from the even split (blocks t * nb / splitThreads .. (t + 1) * nb / splitThreads);
    // a thread that finishes early takes over blocks of another (detail/BlockShare.hpp).
    detail::BlockShare pass1Share, particleShare;
    // Before a parallel region: share's parts are the even split of n particles' blocks.
    void shareEvenly(detail::BlockShare& share, std::int64_t n) const {
        share.resetEven((n + kParticleBlock - 1) / kParticleBlock, std::max(splitThreads, 1));
    }
    // Inside a parallel region: calls f(i) for each particle of the blocks this thread takes
    // of share.
    template <class F>
    void forParticles(detail::BlockShare& share, std::int64_t n, F&& f) {
        share.run(omp_get_thread_num(), omp_get_num_threads(), [&](std::int64_t b) {
            const std::int64_t i1 = std::min(n, (b + 1) * kParticleBlock);
            for (std::int64_t i = b * kParticleBlock; i < i1; ++i) f(i);
        });
    }
    // Velocity Verlet for the particle at place p, with its force f and torque t: the half
    // kick (twice when the last step's second half kick was deferred to here: v += h a;
    // v += h a, the same arithmetic) and the drift, in its records (posr, motion), which the
    // next force pass reads. Returns its displacement since the last list build.
    [[gnu::always_inline]] Vec3 kickDrift(std::int64_t p, bool pend, double dt, const Vec3& f, const Vec3& t) {
        const std::uint8_t fl = placed.flags[p];
        Vec3 x = position(p);
        if (!(fl & Simulation::FlagFixed)) {
            Motion& m = motion[p];
            const double hm = 0.5 * dt * placed.invM[p];
            Vec3 v(m.vx, m.vy, m.vz);
            if (pend) v += hm * f;
            v += hm * f;
            x += dt * v;
            m.vx = v.x(), m.vy = v.y(), m.vz = v.z();
            posr[p].x = x.x(), posr[p].y = x.y(), posr[p].z = x.z();
            if (!(fl & Simulation::FlagRotationLocked)) {
                const double hi = 0.5 * dt * placed.invI[p];
                Vec3 w(m.wx, m.wy, m.wz);
                if (pend) w += hi * t;
                w += hi * t;
                m.wx = w.x(), m.wy = w.y(), m.wz = w.z();
            }
        }
        return x - xRef[p];  // fixed particles count too (one moved by hand has moved)
    }
    // The bounds of the displacements since the last list build (run()'s rebuild test), from
    // the force pass when it did the next step's kick and drift (fuseKick).
    bool fuseKick = false;
    double driftMax2 = 0.0;
    std::array<double, 3> driftLo{}, driftHi{};
    Vec3 position(std::int64_t p) const { return {posr[p].x, posr[p].y, posr[p].z}; }
    Vec3 velocity(std::int64_t p) const { return {motion[p].vx, motion[p].vy, motion[p].vz}; }
    Vec3 angularVelocity(std::int64_t p) const { return {motion[p].wx, motion[p].wy, motion[p].wz}; }
    // Zeroes forces and torques, adds gravity, contacts, walls, modules, local damping.
    // stepDt: the time since the last evaluation (shear increments, dissipation); 0 at start.
    void computeForces(Simulation& sim, int nt, double stepDt);
    template <bool Mixed>
    void forcePass(Simulation& sim, int nt, double dt, bool anyRolling);
    double elasticEnergy(const Simulation& sim) const;
};

namespace detail {
// Widens the bounds of the displacements since the last list build (the largest squared one,
// and the box of them all) by d: run()'s rebuild test.
[[gnu::always_inline]] inline void widenDrift(const Vec3& d, double& max2, double& lx, double& ly, double& lz,
                                              double& hx, double& hy, double& hz) {
    max2 = std::max(max2, d.squaredNorm());
    lx = std::min(lx, d.x());
    ly = std::min(ly, d.y());
    lz = std::min(lz, d.z());
    hx = std::max(hx, d.x());
    hy = std::max(hy, d.y());
    hz = std::max(hz, d.z());
}
// Room for n elements, with a quarter more when it must grow, so that lists whose length
// drifts up from one build to the next are not reallocated at every build.
template <class V>
void reserveFor(V& v, std::size_t n) {
    if (n > v.capacity()) v.reserve(n + n / 4);
}
void buildTopology(const WallMesh& mesh, MeshTopology& topo);
void buildTriangleGrid(const WallMesh& mesh, MeshTopology& topo, double cell);
CompiledLaw compileLaw(const ContactLaw& law);
// Restitution of a head-on Hertz impact with the Tsuji-form dashpot of coefficient
// cSqrt (c = cSqrt sqrt(m* S_n)), and its inverse (SimulationLaws.cpp).
double hertzRestitution(double cSqrt);
double hertzDampingForRestitution(double e);
}  // namespace detail

}  // namespace rockslide::dem
