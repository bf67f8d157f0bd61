// Neighbour search: a cell grid over particles (Verlet half list with skin and its transpose,
// rebuilt when the test in Simulation::run says so), a hashed grid over wall triangles, and the wall
// topology (edges, adjacency) used to count a contact at a shared edge or vertex once.
#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "dem/detail/SimulationImpl.hpp"
#include "dem/detail/TriangleGeometry.hpp"
#include "dem/Errors.hpp"

namespace rockslide::dem {
namespace detail {

void buildTopology(const WallMesh& mesh, MeshTopology& topo) {
    const std::size_t nt = mesh.triangles.size();
    topo.normal.resize(nt);
    topo.triDegenerate.resize(nt);
    topo.edgeId.resize(nt);
    topo.edgeOutward.resize(nt);
    std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> edges;
    std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> edgeTris;  // (tri, side)
    for (std::size_t t = 0; t < nt; ++t) {
        const auto& tri = mesh.triangles[t];
        const Vec3& a = mesh.vertices[tri[0]];
        const Vec3& b = mesh.vertices[tri[1]];
        const Vec3& c = mesh.vertices[tri[2]];
        Vec3 n = (b - a).cross(c - a);
        const double len = n.norm();
        topo.normal[t] = len > 0.0 ? Vec3(n / len) : Vec3(0.0, 0.0, 1.0);
        topo.triDegenerate[t] = !(len > 0.0);  // a segment or a point: no plane of its own
        for (int k = 0; k < 3; ++k) {
            const std::int32_t v0 = tri[k], v1 = tri[(k + 1) % 3];
            const auto key = std::minmax(v0, v1);
            auto [it, inserted] = edges.try_emplace({key.first, key.second},
                                                    static_cast<std::int32_t>(edges.size()));
            if (inserted) edgeTris.emplace_back();
            edgeTris[it->second].push_back({static_cast<std::int32_t>(t), k});
            topo.edgeId[t][k] = it->second;
            // In-plane outward normal of edge k: perpendicular to the edge, away from the
            // opposite vertex.
            const Vec3& p0 = mesh.vertices[v0];
            const Vec3& p1 = mesh.vertices[v1];
            const Vec3& opp = mesh.vertices[tri[(k + 2) % 3]];
            const Vec3 e = (p1 - p0).normalized();
            Vec3 out = (p0 - opp) - (p0 - opp).dot(e) * e;
            const double ol = out.norm();
            topo.edgeOutward[t][k] = ol > 0.0 ? Vec3(out / ol) : Vec3::Zero();
        }
    }
    topo.edgeTriStart.assign(edgeTris.size() + 1, 0);
    topo.edgeTri.clear();
    topo.edgeSide.clear();
    for (std::size_t e = 0; e < edgeTris.size(); ++e) {
        for (auto [t, k] : edgeTris[e]) {
            topo.edgeTri.push_back(t);
            topo.edgeSide.push_back(k);
        }
        topo.edgeTriStart[e + 1] = static_cast<std::int32_t>(topo.edgeTri.size());
    }
    // Vertex -> unit directions of its incident edges.
    std::vector<std::vector<Vec3>> vdirs(mesh.vertices.size());
    for (const auto& [key, id] : edges) {
        const Vec3 d = mesh.vertices[key.second] - mesh.vertices[key.first];
        const double l = d.norm();
        if (l <= 0.0) continue;
        vdirs[key.first].push_back(d / l);
        vdirs[key.second].push_back(-d / l);
    }
    topo.vertexEdgeStart.assign(mesh.vertices.size() + 1, 0);
    topo.vertexEdgeDir.clear();
    for (std::size_t v = 0; v < vdirs.size(); ++v) {
        for (const auto& d : vdirs[v]) topo.vertexEdgeDir.push_back(d);
        topo.vertexEdgeStart[v + 1] = static_cast<std::int32_t>(topo.vertexEdgeDir.size());
    }
}

namespace {
constexpr std::int64_t kKeyOffset = 1 << 20;
inline std::int64_t clampCell(double v) {
    const double c = std::floor(v);
    return static_cast<std::int64_t>(std::clamp(c, -double(kKeyOffset) + 1, double(kKeyOffset) - 2));
}
inline std::int64_t cellKey(std::int64_t ix, std::int64_t iy, std::int64_t iz) {
    return ((ix + kKeyOffset) << 42) | ((iy + kKeyOffset) << 21) | (iz + kKeyOffset);
}
}  // namespace

void buildTriangleGrid(const WallMesh& mesh, MeshTopology& topo, double cell) {
    topo.cellTable.clear();
    topo.cellTris.clear();
    topo.triCentre.clear();
    topo.triRadius.clear();
    if (mesh.triangles.empty()) return;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v);
    topo.origin = lo;
    topo.cell = cell;
    std::vector<std::pair<std::int64_t, std::int32_t>> cells;  // (cell key, triangle)
    topo.triCentre.resize(mesh.triangles.size());
    topo.triRadius.resize(mesh.triangles.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        const auto& tri = mesh.triangles[t];
        Vec3 a = mesh.vertices[tri[0]], b = a;
        for (int k = 1; k < 3; ++k) {
            a = a.cwiseMin(mesh.vertices[tri[k]]);
            b = b.cwiseMax(mesh.vertices[tri[k]]);
        }
        const Vec3 centre = (mesh.vertices[tri[0]] + mesh.vertices[tri[1]] + mesh.vertices[tri[2]]) / 3.0;
        double rad = 0.0;
        for (int k = 0; k < 3; ++k) rad = std::max(rad, (mesh.vertices[tri[k]] - centre).norm());
        topo.triCentre[t] = centre;
        topo.triRadius[t] = rad * (1.0 + 1e-12) + 1e-12 * cell;  // never below the true radius
        const Vec3 ca = (a - lo) / cell, cb = (b - lo) / cell;
        for (std::int64_t ix = clampCell(ca.x()); ix <= clampCell(cb.x()); ++ix)
            for (std::int64_t iy = clampCell(ca.y()); iy <= clampCell(cb.y()); ++iy)
                for (std::int64_t iz = clampCell(ca.z()); iz <= clampCell(cb.z()); ++iz)
                    cells.push_back({cellKey(ix, iy, iz), static_cast<std::int32_t>(t)});
    }
    std::sort(cells.begin(), cells.end());
    std::size_t occupied = 0;
    for (std::size_t k = 0; k < cells.size(); ++k)
        if (k == 0 || cells[k].first != cells[k - 1].first) ++occupied;
    std::size_t cap = 16;
    while (cap < 2 * occupied) cap *= 2;
    topo.cellTable.assign(cap, MeshTopology::CellSlot{});
    topo.cellTris.resize(cells.size());
    for (std::size_t k = 0; k < cells.size();) {
        std::size_t e = k;
        while (e < cells.size() && cells[e].first == cells[k].first) {
            topo.cellTris[e] = cells[e].second;
            ++e;
        }
        const std::int64_t key = cells[k].first;
        for (std::size_t h = (static_cast<std::uint64_t>(key) * 0x9E3779B97F4A7C15ull) >> 20 & (cap - 1);;
             h = (h + 1) & (cap - 1))
            if (topo.cellTable[h].key < 0) {
                topo.cellTable[h] = {key, static_cast<std::int32_t>(k), static_cast<std::int32_t>(e)};
                break;
            }
        k = e;
    }
}

// Triangles whose distance to the sphere (centre c, radius reach) may be below reach.
void queryTriangles(const WallMesh& mesh, const MeshTopology& topo, const Vec3& c, double reach,
                    std::vector<std::int32_t>& out) {
    out.clear();
    if (topo.cellTable.empty()) return;
    const Vec3 ca = (c - Vec3::Constant(reach) - topo.origin) / topo.cell;
    const Vec3 cb = (c + Vec3::Constant(reach) - topo.origin) / topo.cell;
    int cellsHit = 0;
    for (std::int64_t ix = clampCell(ca.x()); ix <= clampCell(cb.x()); ++ix)
        for (std::int64_t iy = clampCell(ca.y()); iy <= clampCell(cb.y()); ++iy)
            for (std::int64_t iz = clampCell(ca.z()); iz <= clampCell(cb.z()); ++iz) {
                std::int32_t b, e;
                topo.findCell(cellKey(ix, iy, iz), b, e);
                if (b == e) continue;
                ++cellsHit;
                for (std::int32_t k = b; k < e; ++k) {
                    const std::int32_t t = topo.cellTris[k];
                    const double lim = reach + topo.triRadius[t];
                    // Within reach of its bounding sphere and of its plane (a triangle is no
                    // nearer than its plane): cheap tests before the exact one below.
                    // (Inflated by 1e-9: it never rejects what the exact test keeps.)
                    if ((c - topo.triCentre[t]).squaredNorm() <= lim * lim &&
                        (topo.triDegenerate[t] ||
                         std::abs(topo.normal[t].dot(c - topo.triCentre[t])) <= reach * (1.0 + 1e-9)))
                        out.push_back(t);
                }
            }
    if (cellsHit > 1) {
        std::sort(out.begin(), out.end());
        out.erase(std::unique(out.begin(), out.end()), out.end());
    }
    const double r2 = reach * reach;
    std::size_t w = 0;
    for (std::int32_t t : out) {
        const auto& tri = mesh.triangles[t];
        const auto cp = closestPointOnTriangle(c, mesh.vertices[tri[0]], mesh.vertices[tri[1]],
                                               mesh.vertices[tri[2]]);
        if ((c - cp.point).squaredNorm() < r2) out[w++] = t;
    }
    out.resize(w);
}

// A uniform cell grid over the particles' bounding box (cells capped at ~4 N + 4096 by
// coarsening), counting-sorted so each cell lists its particles in ascending index order.
struct ParticleGrid {
    Vec3 lo;
    double cell = 1.0;
    std::int64_t nx = 1, ny = 1, nz = 1;
    std::vector<std::int32_t> start, items;

    // cellOf, fill: scratch (kept by the caller between builds).
    // x(i): the position of particle i < n.
    template <class Pos>
    void build(std::int64_t n, Pos&& x, double cellSize, std::vector<std::int32_t>& cellOf,
               std::vector<std::int32_t>& fill) {
        lo = Vec3::Constant(std::numeric_limits<double>::infinity());
        Vec3 hi = -lo;
        for (std::int64_t i = 0; i < n; ++i) {
            lo = lo.cwiseMin(x(i));
            hi = hi.cwiseMax(x(i));
        }
        cell = cellSize;
        const double cap = 4.0 * static_cast<double>(n) + 4096.0;
        for (;;) {
            const Vec3 ext = (hi - lo) / cell;
            const double cells = (std::floor(ext.x()) + 1) * (std::floor(ext.y()) + 1) *
                                 (std::floor(ext.z()) + 1);
            if (cells <= cap) break;
            cell *= 1.26;
        }
        nx = static_cast<std::int64_t>(std::floor((hi.x() - lo.x()) / cell)) + 1;
        ny = static_cast<std::int64_t>(std::floor((hi.y() - lo.y()) / cell)) + 1;
        nz = static_cast<std::int64_t>(std::floor((hi.z() - lo.z()) / cell)) + 1;
        start.assign(static_cast<std::size_t>(nx * ny * nz + 1), 0);
        cellOf.resize(static_cast<std::size_t>(n));
        for (std::int64_t i = 0; i < n; ++i) {
            cellOf[i] = static_cast<std::int32_t>(index(x(i)));
            ++start[cellOf[i] + 1];
        }
        for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
        items.resize(static_cast<std::size_t>(n));
        fill.assign(start.begin(), start.end() - 1);
        for (std::int64_t i = 0; i < n; ++i) items[fill[cellOf[i]]++] = static_cast<std::int32_t>(i);
    }
    void build(std::span<const Vec3> x, double cellSize) {
        std::vector<std::int32_t> cellOf, fill;
        build(static_cast<std::int64_t>(x.size()), [&](std::int64_t i) { return x[i]; }, cellSize, cellOf, fill);
    }
    std::int64_t coord(double v, double l, std::int64_t m) const {
        return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((v - l) / cell)), 0, m - 1);
    }
    std::int64_t index(const Vec3& p) const {
        return (coord(p.z(), lo.z(), nz) * ny + coord(p.y(), lo.y(), ny)) * nx + coord(p.x(), lo.x(), nx);
    }
    // Calls f(k0, k1) for each run items[k0, k1) of particles in the 27 cells around p (one
    // run per row of three cells).
    template <class F>
    void forNeighbourRuns(const Vec3& p, F&& f) const {
        const std::int64_t cx = coord(p.x(), lo.x(), nx), cy = coord(p.y(), lo.y(), ny),
                           cz = coord(p.z(), lo.z(), nz);
        for (std::int64_t z = std::max<std::int64_t>(cz - 1, 0); z <= std::min(cz + 1, nz - 1); ++z)
            for (std::int64_t y = std::max<std::int64_t>(cy - 1, 0); y <= std::min(cy + 1, ny - 1); ++y) {
                const std::int64_t row = (z * ny + y) * nx;
                const std::int64_t c0 = row + std::max<std::int64_t>(cx - 1, 0);
                const std::int64_t c1 = row + std::min(cx + 1, nx - 1);
                f(start[c0], start[c1 + 1]);
            }
    }
    // Calls f(j) for every particle in the 27 cells around p.
    template <class F>
    void forNeighbours(const Vec3& p, F&& f) const {
        forNeighbourRuns(p, [&](std::int32_t k0, std::int32_t k1) {
            for (std::int32_t k = k0; k < k1; ++k) f(items[k]);
        });
    }
};

// Builds a CSR list (start, items) from per-particle candidate lists computed in parallel
// (each particle's list is independent of the thread count, so is the result), in the
// scratch arrays of `scratch`.
template <class Fill>
void buildCsr(std::int64_t n, int nt, std::vector<std::int32_t>& start,
              std::vector<std::int32_t>& items, Simulation::Impl::ListScratch& scratch, Fill&& fill) {
    start.assign(static_cast<std::size_t>(n + 1), 0);
    auto& buffers = scratch.buffers;
    auto& offset = scratch.offset;
    auto& owner = scratch.owner;
    buffers.resize(static_cast<std::size_t>(nt));
    offset.resize(static_cast<std::size_t>(n));
    owner.resize(static_cast<std::size_t>(n));
#pragma omp parallel num_threads(nt)
    {
        const int tid = omp_get_thread_num();
        // The thread's buffer is moved to its own stack while it grows: the vector objects
        // of the threads share a cache line, and each insert writes its end pointer.
        std::vector<std::int32_t> buf;
        buf.swap(buffers[tid]);
        buf.clear();
        std::vector<std::int32_t> local;
#pragma omp for schedule(dynamic, 256) nowait
        for (std::int64_t i = 0; i < n; ++i) {
            local.clear();
            fill(i, local);
            offset[i] = static_cast<std::int64_t>(buf.size());
            owner[i] = tid;
            start[i + 1] = static_cast<std::int32_t>(local.size());
            buf.insert(buf.end(), local.begin(), local.end());
        }
        buffers[tid].swap(buf);
    }
    for (std::int64_t i = 0; i < n; ++i) start[i + 1] += start[i];
    reserveFor(items, static_cast<std::size_t>(start[n]));
    items.resize(static_cast<std::size_t>(start[n]));
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
        const auto& buf = buffers[owner[i]];
        std::copy(buf.begin() + offset[i], buf.begin() + offset[i] + (start[i + 1] - start[i]),
                  items.begin() + start[i]);
    }
}

}  // namespace detail

namespace {
// v[q] = v[oldPlace[q] * stride + s] for s < stride, through `tmp` (kept between builds; copied
// back rather than swapped, so that no array takes over a buffer of another's size).
template <class T>
void permute(std::vector<T>& v, std::vector<T>& tmp, const std::vector<std::int32_t>& oldPlace,
             std::int64_t stride, int nt) {
    const auto n = static_cast<std::int64_t>(oldPlace.size());
    tmp.resize(v.size());
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::int64_t q = 0; q < n; ++q)
        for (std::int64_t s = 0; s < stride; ++s) tmp[q * stride + s] = v[oldPlace[q] * stride + s];
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::int64_t k = 0; k < n * stride; ++k) v[k] = tmp[k];
}
}  // namespace

void Simulation::Impl::reorder(int nt) {
    const auto n = static_cast<std::int64_t>(order.size());
    ListScratch& scratch = listScratch;
    std::vector<std::int32_t>& oldPlace = scratch.oldPlace;  // the identity (ensureLists)
    if (n == 0) return;
    // Cells of the largest diameter, ordered with the box's longest axis slowest (slabs
    // across it), then the second, then the third; within a cell, ascending particle index.
    // The order depends on the positions alone: the same for any thread count.
    double cell = 0.0;
    for (const PosR& q : posr) cell = std::max(cell, 2.0 * q.r);
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (std::int64_t p = 0; p < n; ++p) {
        lo = lo.cwiseMin(position(p));
        hi = hi.cwiseMax(position(p));
    }
    std::array<int, 3> axis{0, 1, 2};
    const Vec3 ext = hi - lo;
    std::stable_sort(axis.begin(), axis.end(), [&](int a, int b) { return ext[a] > ext[b]; });
    const double cap = 4.0 * static_cast<double>(n) + 4096.0;  // as ParticleGrid: cells ~ particles
    for (;;) {
        double cells = 1.0;
        for (int a = 0; a < 3; ++a) cells *= std::floor(ext[a] / cell) + 1.0;
        if (cells <= cap) break;
        cell *= 1.26;
    }
    std::array<std::int64_t, 3> m{};
    for (int a = 0; a < 3; ++a) m[a] = static_cast<std::int64_t>(std::floor(ext[axis[a]] / cell)) + 1;
    auto coord = [&](const Vec3& x, int a) {
        return std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((x[axis[a]] - lo[axis[a]]) / cell)), 0,
                                        m[a] - 1);
    };
    std::vector<std::int32_t>& key = scratch.cellOf;
    std::vector<std::int32_t>& start = scratch.fill;
    key.resize(static_cast<std::size_t>(n));
    start.assign(static_cast<std::size_t>(m[0] * m[1] * m[2] + 1), 0);
    for (std::int64_t i = 0; i < n; ++i) {
        const Vec3 x = position(placeOf[i]);
        key[i] = static_cast<std::int32_t>((coord(x, 0) * m[1] + coord(x, 1)) * m[2] + coord(x, 2));
        ++start[key[i] + 1];
    }
    for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
    std::vector<std::int32_t>& next = scratch.newOrder;
    next.resize(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) next[start[key[i]]++] = static_cast<std::int32_t>(i);
    if (next == order) return;
    for (std::int64_t q = 0; q < n; ++q) oldPlace[q] = placeOf[next[q]];
    order.swap(next);
    for (std::int64_t q = 0; q < n; ++q) placeOf[order[q]] = static_cast<std::int32_t>(q);
    Placed& P = placed;
    permute(posr, scratch.tmpPosR, oldPlace, 1, nt);
    permute(motion, scratch.tmpMotion, oldPlace, 1, nt);
    for (auto* a : {&P.f, &P.t}) permute(*a, scratch.tmpVec3, oldPlace, 1, nt);
    for (auto* a : {&P.m, &P.invM, &P.invI}) permute(*a, scratch.tmpDouble, oldPlace, 1, nt);
    permute(P.material, scratch.tmpInt, oldPlace, 1, nt);
    permute(P.flags, scratch.tmpByte, oldPlace, 1, nt);
    permute(slotCount, scratch.tmpByte, oldPlace, 1, nt);
    permute(slotNormal, scratch.tmpVec3, oldPlace, kWallSlots, nt);
    permute(slotShear, scratch.tmpVec3, oldPlace, kWallSlots, nt);
    permute(slotEnergy, scratch.tmpDouble, oldPlace, kWallSlots, nt);
    if (wallAt.size() == static_cast<std::size_t>(n)) permute(wallAt, scratch.tmpVec3, oldPlace, 1, nt);
}

void Simulation::Impl::ensureLists(Simulation& sim, int nt) {
    if (listsValid) return;
    const auto n = static_cast<std::int64_t>(sim.size());
    double rMax = 0.0;
    for (const PosR& q : posr) rMax = std::max(rMax, q.r);
    if (slotCount.size() != static_cast<std::size_t>(n)) {  // particles added: no wall contact yet
        slotCount.resize(static_cast<std::size_t>(n), 0);
        slotNormal.resize(static_cast<std::size_t>(n) * kWallSlots, Vec3::Zero());
        slotShear.resize(static_cast<std::size_t>(n) * kWallSlots, Vec3::Zero());
        slotEnergy.resize(static_cast<std::size_t>(n) * kWallSlots, 0.0);
    }
    listScratch.oldPlace.resize(static_cast<std::size_t>(n));
    std::iota(listScratch.oldPlace.begin(), listScratch.oldPlace.end(), 0);
    if (reorderDue) reorder(nt);
    reorderDue = false;
    ListScratch& scratch = listScratch;
    detail::ParticleGrid grid;
    grid.start.swap(cellStart);  // their memory, kept between builds
    grid.items.swap(cellParticles);
    grid.build(n, [this](std::int64_t i) { return position(i); }, 2.0 * rMax + skin, scratch.cellOf, scratch.fill);

    // Keep the old list to carry tangential histories over.
    scratch.oldStart.swap(pairStart);
    scratch.oldJ.swap(pairJ);
    scratch.oldShear.swap(pairShear);
    scratch.oldTouch.swap(pairTouch);
    const std::vector<std::int32_t>& oldStart = scratch.oldStart;
    const std::vector<std::int32_t>& oldJ = scratch.oldJ;
    const std::vector<Vec3>& oldShear = scratch.oldShear;
    const std::vector<std::uint8_t>& oldTouch = scratch.oldTouch;
    detail::buildCsr(n, nt, pairStart, pairJ, scratch, [&](std::int64_t i, std::vector<std::int32_t>& out) {
        const Vec3 xi = position(i);
        const double ri = posr[i].r + skin;
        // Room for every candidate, then a branch-free sweep keeps the partners (j > i, within
        // r_i + r_j + skin): neither test is predictable, and a mispredicted branch per
        // candidate cost more than the test.
        std::size_t room = 0;
        grid.forNeighbourRuns(xi, [&](std::int32_t k0, std::int32_t k1) { room += static_cast<std::size_t>(k1 - k0); });
        out.resize(room);
        std::size_t m = 0;
        const std::int32_t* items = grid.items.data();
        grid.forNeighbourRuns(xi, [&](std::int32_t k0, std::int32_t k1) {
            for (std::int32_t k = k0; k < k1; ++k) {
                const std::int32_t j = items[k];
                const double cut = ri + posr[j].r;
                const bool keep = (j > i) & ((position(j) - xi).squaredNorm() < cut * cut);
                out[m] = j;
                m += keep;
            }
        });
        out.resize(m);
        std::sort(out.begin(), out.end());
    });
    const std::size_t np = pairJ.size();
    detail::reserveFor(pairShear, np);
    detail::reserveFor(pairLaw, np);
    detail::reserveFor(pairTouch, np);
    pairShear.resize(np);  // each slot written below (in parallel)
    pairLaw.resize(np);
    pairTouch.resize(np);
    // Histories carry over from the old list, where the pair is (a, b), a < b, of the two
    // particles' old places (a row ascending in b). The shear force is the one on the pair's
    // first particle: negated if the new order has swapped them (exact).
    const auto oldN = static_cast<std::int64_t>(oldStart.empty() ? 0 : oldStart.size() - 1);
    const std::vector<std::int32_t>& oldPlace = scratch.oldPlace;
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
        const std::int32_t mi = placed.material[i];
        const std::int32_t oi = oldPlace[i];
        for (std::int32_t k = pairStart[i]; k < pairStart[i + 1]; ++k) {
            const std::int32_t j = pairJ[k];
            pairLaw[k] = static_cast<std::uint16_t>(mi * nMaterials + placed.material[j]);
            pairShear[k].setZero();
            pairTouch[k] = 0;
            const std::int32_t oj = oldPlace[j];
            const std::int32_t a = std::min(oi, oj), b = std::max(oi, oj);
            if (a >= oldN) continue;
            const auto row0 = oldJ.begin() + oldStart[a], row1 = oldJ.begin() + oldStart[a + 1];
            const auto it = std::lower_bound(row0, row1, b);
            if (it != row1 && *it == b) {
                const auto ko = it - oldJ.begin();
                pairShear[k] = oi < oj ? oldShear[ko] : Vec3(-oldShear[ko]);
                pairTouch[k] = oldTouch[ko];
            }
        }
    }

    // Wall candidates: queried again for the particles that have moved more than kWallRequery
    // skin since their list was made (all of them after a change of the particles or the mesh:
    // wallAt NaN), the others' lists kept (most of a slow deposit's, while a few fast spheres
    // force builds). A superset of the touching triangles in ascending order gives the same
    // contacts in the same order, so the bits do not depend on which lists were kept.
    const WallMesh& mesh = sim.m_mesh;
    scratch.oldWallStart.swap(wallStart);
    scratch.oldWallTri.swap(wallTri);
    if (wallAt.size() != static_cast<std::size_t>(n) || scratch.oldWallStart.size() != static_cast<std::size_t>(n + 1))
        wallAt.assign(static_cast<std::size_t>(n), Vec3::Constant(std::numeric_limits<double>::quiet_NaN()));
    const double requery2 = kWallRequery * kWallRequery * skin * skin;
    const double wallReach = (1.0 + kWallRequery) * skin;
    detail::buildCsr(n, nt, wallStart, wallTri, scratch, [&](std::int64_t i, std::vector<std::int32_t>& out) {
        const Vec3 xi = position(i);
        if (!((xi - wallAt[i]).squaredNorm() <= requery2)) {  // NaN: never queried
            detail::queryTriangles(mesh, topo, xi, posr[i].r + wallReach, out);
            wallAt[i] = xi;
            return;
        }
        const std::int32_t o = scratch.oldPlace[i];
        out.assign(scratch.oldWallTri.begin() + scratch.oldWallStart[o], scratch.oldWallTri.begin() + scratch.oldWallStart[o + 1]);
    });
    grid.start.swap(cellStart);
    grid.items.swap(cellParticles);
    xRef.resize(static_cast<std::size_t>(n));
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::int64_t i = 0; i < n; ++i) xRef[i] = position(i);
    deriveListData(sim, nt);
    listsValid = true;
    ++sim.m_rebuilds;
}

void Simulation::Impl::deriveListData(const Simulation& sim, int nt) {
    const auto n = static_cast<std::int64_t>(sim.size());
    if (pairStart.size() != static_cast<std::size_t>(n + 1)) {  // no list yet
        pairConst.clear();
        pairI.clear();
        deriveLinks(n, nt);
        planPartition(sim, nt);
        return;
    }
    detail::reserveFor(pairConst, pairJ.size());
    detail::reserveFor(pairI, pairJ.size());
    pairConst.resize(pairJ.size());
    pairI.resize(pairJ.size());
    uniformPairLaw = pairLaw.empty() ? 0 : pairLaw[0];
    for (std::uint16_t law : pairLaw)
        if (law != uniformPairLaw) uniformPairLaw = -1;
    // The pair kernel's sub-models: those of the first slot's law, if every slot's law has them.
    pairModelsMixed = false;
    if (!pairLaw.empty()) {
        const CompiledLaw& first = compiled[pairLaw[0]];
        pairNormal = first.normal;
        pairTangential = first.tangential;
        if (uniformPairLaw < 0)
            for (std::uint16_t law : pairLaw)
                if (compiled[law].normal != pairNormal || compiled[law].tangential != pairTangential) {
                    pairModelsMixed = true;
                    break;
                }
    }
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::int64_t i = 0; i < n; ++i)
        for (std::int32_t k = pairStart[i]; k < pairStart[i + 1]; ++k) {
            const std::int32_t j = pairJ[k];
            const double mi = placed.m[i], mj = placed.m[j], ri = posr[i].r, rj = posr[j].r;
            pairConst[k] = {mi * mj / (mi + mj), ri * rj / (ri + rj)};
            pairI[k] = static_cast<std::int32_t>(i);
        }
    deriveLinks(n, nt);
    buildPlaneMask(sim);
    planPartition(sim, nt);
}

void Simulation::Impl::deriveLinks(std::int64_t n, int nt) {
    const std::int64_t nb = (n + kParticleBlock - 1) / kParticleBlock;
    const bool lists = pairStart.size() == static_cast<std::size_t>(n + 1);
    pairLink.resize(pairJ.size());
    blockLink.assign(static_cast<std::size_t>(nb + 1), 0);
    // Two sweeps over each block's slots (in parallel over blocks): the number of blocks its
    // links go to, then, with the links numbered, each slot's link and each link's room.
    // seen[B] == b marks block B as a target of block b; linkOf[B] is its link.
    auto sweep = [&](bool fillIn) {
#pragma omp parallel num_threads(nt)
        {
            std::vector<std::int64_t> seen(static_cast<std::size_t>(nb), -1);
            std::vector<std::int32_t> targets, linkOf(fillIn ? static_cast<std::size_t>(nb) : 0);
#pragma omp for schedule(static)
            for (std::int64_t b = 0; b < nb; ++b) {
                const std::int32_t k0 = pairStart[b * kParticleBlock];
                const std::int32_t k1 = pairStart[std::min(n, (b + 1) * kParticleBlock)];
                targets.clear();
                for (std::int32_t k = k0; k < k1; ++k) {
                    const std::int64_t bj = pairJ[k] / kParticleBlock;
                    if (seen[bj] != b) {
                        seen[bj] = b;
                        targets.push_back(static_cast<std::int32_t>(bj));
                    }
                }
                if (!fillIn) {
                    blockLink[b + 1] = static_cast<std::int32_t>(targets.size());
                    continue;
                }
                std::sort(targets.begin(), targets.end());
                for (std::size_t a = 0; a < targets.size(); ++a) {
                    const std::int32_t l = blockLink[b] + static_cast<std::int32_t>(a);
                    linkTarget[l] = targets[a];
                    linkSource[l] = static_cast<std::int32_t>(b);
                    linkOf[targets[a]] = l;
                }
                for (std::int32_t k = k0; k < k1; ++k) {
                    const std::int64_t bj = pairJ[k] / kParticleBlock;
                    pairLink[k] = linkOf[bj];
                    ++linkStart[static_cast<std::size_t>(pairLink[k]) + 1];  // room, one per slot
                }
            }
        }
    };
    if (lists) sweep(false);
    for (std::int64_t b = 0; b < nb; ++b) blockLink[b + 1] += blockLink[b];
    const auto nl = static_cast<std::size_t>(blockLink[nb]);
    linkStart.assign(nl + 1, 0);
    linkTarget.resize(nl);
    linkSource.resize(nl);
    if (lists) sweep(true);
    for (std::size_t l = 0; l < nl; ++l) linkStart[l + 1] += linkStart[l];
    linkEnd.assign(linkStart.begin(), linkStart.end() - 1);
    detail::reserveFor(shares, static_cast<std::size_t>(linkStart[nl]));
    shares.resize(static_cast<std::size_t>(linkStart[nl]));
    // The links into each block, in ascending source block (links are numbered by source).
    targetStart.assign(static_cast<std::size_t>(nb + 1), 0);
    for (std::int32_t bt : linkTarget) ++targetStart[static_cast<std::size_t>(bt) + 1];
    for (std::int64_t b = 0; b < nb; ++b) targetStart[b + 1] += targetStart[b];
    targetLink.resize(nl);
    std::vector<std::int32_t>& fill = listScratch.fill;
    fill.assign(targetStart.begin(), targetStart.end() - 1);
    for (std::size_t l = 0; l < nl; ++l)
        targetLink[static_cast<std::size_t>(fill[linkTarget[l]]++)] = static_cast<std::int32_t>(l);
}

void Simulation::Impl::buildPlaneMask(const Simulation& sim) {
    // A plane farther than r + skin from a particle at the build cannot touch it before the
    // next build (the wall test rebuilds once any particle has moved by the skin).
    planeMask.assign(xRef.size(), ~std::uint32_t{0});
    if (planes.size() > kMaskPlanes) return;
    for (std::size_t i = 0; i < xRef.size(); ++i) {
        std::uint32_t m = 0;
        for (std::size_t p = 0; p < planes.size(); ++p)
            if ((xRef[i] - planes[p].point).dot(planes[p].normal) < posr[i].r + skin) m |= std::uint32_t{1} << p;
        planeMask[i] = m;
    }
}

void Simulation::Impl::planPartition(const Simulation& sim, int nt) {
    const auto n = static_cast<std::int64_t>(sim.size());
    const std::int64_t nb = (n + kParticleBlock - 1) / kParticleBlock;
    nt = std::max(nt, 1);
    splitThreads = nt;
    threadBlock.assign(static_cast<std::size_t>(nt + 1), nb);
    threadBlock[0] = 0;
    const bool lists = pairStart.size() == static_cast<std::size_t>(n + 1) &&
                       wallStart.size() == static_cast<std::size_t>(n + 1);
    std::vector<double> cost(static_cast<std::size_t>(nb), 0.0);
    double measured = 0.0;
    if (blockSeconds.size() == static_cast<std::size_t>(nb))
        for (double t : blockSeconds) measured += t;
    double total = 0.0;
    for (std::int64_t b = 0; b < nb; ++b) {
        const std::int64_t i0 = b * kParticleBlock, i1 = std::min(n, i0 + kParticleBlock);
        double c;
        if (measured > 0.0) {
            c = blockSeconds[b];
        } else {
            // Before any measurement, a model in units of one list entry's distance check: a
            // particle's own update, its list entries, touching pairs and wall candidates.
            c = 4.0 * static_cast<double>(i1 - i0);
            if (lists) {
                c += static_cast<double>(pairStart[i1] - pairStart[i0]);
                for (std::int32_t k = pairStart[i0]; k < pairStart[i1]; ++k) c += 6.0 * pairTouch[k];
                c += 8.0 * static_cast<double>(wallStart[i1] - wallStart[i0]);
            }
        }
        cost[b] = c;
        total += c;
    }
    blockSeconds.assign(static_cast<std::size_t>(nb), 0.0);
    double acc = 0.0;
    int t = 1;
    for (std::int64_t b = 0; b < nb && t < nt; ++b) {
        acc += cost[b];
        while (t < nt && acc >= total * static_cast<double>(t) / static_cast<double>(nt)) threadBlock[t++] = b + 1;
    }
    // The force pass's parts: a part's tail, its blocks with links into a later part, runs
    // first, so that the next part's first blocks find their sources done sooner. The tails
    // are parts 0 .. nt - 1, the rest of each part parts nt .. 2 nt - 1 (thread t takes parts
    // t and nt + t, then helps with others').
    const bool links = blockLink.size() == static_cast<std::size_t>(nb + 1);
    partRanges.assign(static_cast<std::size_t>(2 * nt), {0, 0});
    for (int p = 0; p < nt; ++p) {
        const std::int64_t b0 = threadBlock[p], b1 = threadBlock[p + 1];
        std::int64_t tail = b1;
        for (std::int64_t b = b0; links && b < b1 && tail == b1; ++b)
            for (std::int32_t l = blockLink[b]; l < blockLink[b + 1]; ++l)
                if (linkTarget[l] >= b1) tail = b;
        partRanges[static_cast<std::size_t>(p)] = {tail, b1};
        partRanges[static_cast<std::size_t>(nt + p)] = {b0, tail};
    }
}

std::vector<std::pair<std::int32_t, std::int32_t>> Simulation::neighbourPairs(double gap) const {
    std::vector<std::pair<std::int32_t, std::int32_t>> pairs;
    if (size() == 0) return pairs;
    double rMax = 0.0;
    for (double r : m_r) rMax = std::max(rMax, r);
    detail::ParticleGrid grid;
    grid.build(m_x, 2.0 * rMax + std::max(gap, 0.0) + 1e-12);
    std::vector<std::int32_t> local;
    for (std::int32_t i = 0; i < static_cast<std::int32_t>(size()); ++i) {
        local.clear();
        grid.forNeighbours(m_x[i], [&](std::int32_t j) {
            if (j <= i) return;
            const double d = (m_x[j] - m_x[i]).norm() - m_r[i] - m_r[j];
            if (d <= gap) local.push_back(j);
        });
        std::sort(local.begin(), local.end());
        for (auto j : local) pairs.emplace_back(i, j);
    }
    return pairs;
}

}  // namespace rockslide::dem
