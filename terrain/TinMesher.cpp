#include "terrain/TinMesher.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <stdexcept>

#include "pipeline/Errors.hpp"

namespace rockslide {
namespace {

using i64 = std::int64_t;

struct Tri {
    int v[3];
    int n[3];  // neighbour across the edge opposite v[k]; -1 on the hull
    int cand = -1, candCorr = -1;
    double err = 0, errCorr = 0;
    int version = 0;
};

struct HeapItem {
    double err;
    int tri, version;
    bool operator<(const HeapItem& o) const { return err < o.err || (err == o.err && tri > o.tri); }
};

class Greedy {
public:
    Greedy(const Raster& dem, const std::vector<char>& corridor) : m_dem(dem), m_corr(corridor) {
        m_nc = dem.cols();
        m_nr = dem.rows();
        m_z.resize(static_cast<std::size_t>(m_nc) * m_nr);
        for (int J = 0; J < m_nr; ++J)
            for (int i = 0; i < m_nc; ++i) {
                double z = dem.at(i, m_nr - 1 - J);
                if (std::isnan(z)) throw IoError("dem", "the DEM holds nodata cells; mesh an ingested DEM");
                m_z[idx(i, J)] = z;
            }
        m_vertexOf.assign(m_z.size(), -1);
        int c00 = addVertex(0, 0), c10 = addVertex(m_nc - 1, 0), c11 = addVertex(m_nc - 1, m_nr - 1), c01 = addVertex(0, m_nr - 1);
        m_t.push_back(makeTri(c00, c10, c11, -1, 1, -1));
        m_t.push_back(makeTri(c00, c11, c01, -1, -1, 0));
        m_triCount = 2;
        m_stamp.assign(2, 0);
        rescan(0);
        rescan(1);
    }

    int triangles() const { return m_triCount; }

    // Inserts the worst sample (of the corridor when corridorOnly); false if none is above bound.
    bool step(bool corridorOnly, double bound) {
        auto& heap = corridorOnly ? m_heapCorr : m_heap;
        while (!heap.empty()) {
            HeapItem top = heap.top();
            if (m_t[top.tri].version != top.version) {
                heap.pop();
                continue;
            }
            if (top.err <= bound) return false;
            heap.pop();
            int g = corridorOnly ? m_t[top.tri].candCorr : m_t[top.tri].cand;
            if (g < 0) continue;
            insert(top.tri, g);
            return true;
        }
        return false;
    }

    TinResult result(double originX, double originY, double cs) const {
        TinResult r;
        r.originX = originX;
        r.originY = originY;
        for (std::size_t k = 0; k < m_vx.size(); ++k)
            r.mesh.vertices.emplace_back((m_vx[k] + 0.5) * cs, (m_vy[k] + 0.5) * cs, m_z[idx(m_vx[k], m_vy[k])]);
        for (const auto& t : m_t) r.mesh.triangles.push_back({t.v[0], t.v[1], t.v[2]});
        r.mesh.surfaceIds.assign(m_t.size(), static_cast<std::int32_t>(SurfaceId::Other));
        // Exact errors over every sample (each sample counted once).
        std::vector<char> seen(m_z.size(), 0);
        double sum2 = 0, maxE = 0, maxC = 0;
        int n = 0, nc = 0;
        for (const auto& t : m_t) {
            forEachInside(t, [&](int g, double zt) {
                if (seen[g]) return;
                seen[g] = 1;
                double e = std::abs(m_z[g] - zt);
                sum2 += e * e;
                maxE = std::max(maxE, e);
                n++;
                if (!m_corr.empty() && m_corr[g]) {
                    maxC = std::max(maxC, e);
                    nc++;
                }
            });
        }
        r.samples = n;
        r.maxErrorM = maxE;
        r.rmsErrorM = n ? std::sqrt(sum2 / n) : 0.0;
        r.corridorMaxErrorM = maxC;
        r.corridorSamples = nc;
        return r;
    }

private:
    std::size_t idx(int i, int J) const { return static_cast<std::size_t>(J) * m_nc + i; }

    int addVertex(int i, int J) {
        m_vx.push_back(i);
        m_vy.push_back(J);
        int id = static_cast<int>(m_vx.size()) - 1;
        m_vertexOf[idx(i, J)] = id;
        return id;
    }

    static Tri makeTri(int a, int b, int c, int na, int nb, int nc) {
        Tri t;
        t.v[0] = a;
        t.v[1] = b;
        t.v[2] = c;
        t.n[0] = na;
        t.n[1] = nb;
        t.n[2] = nc;
        return t;
    }

    i64 orient(int a, int b, i64 px, i64 py) const {
        return (i64(m_vx[b]) - m_vx[a]) * (py - m_vy[a]) - (i64(m_vy[b]) - m_vy[a]) * (px - m_vx[a]);
    }

    // > 0 if d is strictly inside the circumcircle of CCW (a, b, c). Exact in 64-bit for
    // grids up to 20,000 cells a side (checked in meshDemGreedy): |terms| < 2e4 * 2e4 * 8e8.
    bool inCircle(int a, int b, int c, int d) const {
        i64 adx = i64(m_vx[a]) - m_vx[d], ady = i64(m_vy[a]) - m_vy[d];
        i64 bdx = i64(m_vx[b]) - m_vx[d], bdy = i64(m_vy[b]) - m_vy[d];
        i64 cdx = i64(m_vx[c]) - m_vx[d], cdy = i64(m_vy[c]) - m_vy[d];
        i64 al = adx * adx + ady * ady, bl = bdx * bdx + bdy * bdy, cl = cdx * cdx + cdy * cdy;
        i64 det = adx * (bdy * cl - bl * cdy) - ady * (bdx * cl - bl * cdx) + al * (bdx * cdy - bdy * cdx);
        return det > 0;
    }

    template <typename F>
    void forEachInside(const Tri& t, F&& f) const {
        int a = t.v[0], b = t.v[1], c = t.v[2];
        int i0 = std::min({m_vx[a], m_vx[b], m_vx[c]}), i1 = std::max({m_vx[a], m_vx[b], m_vx[c]});
        int j0 = std::min({m_vy[a], m_vy[b], m_vy[c]}), j1 = std::max({m_vy[a], m_vy[b], m_vy[c]});
        i64 area = orient(a, b, m_vx[c], m_vy[c]);
        double za = m_z[idx(m_vx[a], m_vy[a])], zb = m_z[idx(m_vx[b], m_vy[b])], zc = m_z[idx(m_vx[c], m_vy[c])];
        for (int J = j0; J <= j1; ++J) {
            for (int i = i0; i <= i1; ++i) {
                i64 w0 = orient(b, c, i, J), w1 = orient(c, a, i, J), w2 = orient(a, b, i, J);
                if (w0 < 0 || w1 < 0 || w2 < 0) continue;
                double zt = (w0 * za + w1 * zb + w2 * zc) / static_cast<double>(area);
                f(static_cast<int>(idx(i, J)), zt);
            }
        }
    }

    void rescan(int ti) {
        Tri& t = m_t[ti];
        t.version++;
        t.cand = t.candCorr = -1;
        t.err = t.errCorr = 0;
        forEachInside(t, [&](int g, double zt) {
            if (m_vertexOf[g] >= 0) return;
            double e = std::abs(m_z[g] - zt);
            if (e > t.err) {
                t.err = e;
                t.cand = g;
            }
            if (!m_corr.empty() && m_corr[g] && e > t.errCorr) {
                t.errCorr = e;
                t.candCorr = g;
            }
        });
        if (t.cand >= 0) m_heap.push({t.err, ti, t.version});
        if (t.candCorr >= 0) m_heapCorr.push({t.errCorr, ti, t.version});
    }

    void replaceNeighbour(int tri, int oldN, int newN) {
        if (tri < 0) return;
        for (int& k : m_t[tri].n)
            if (k == oldN) k = newN;
    }

    int newTri(const Tri& t) {
        m_t.push_back(t);
        m_stamp.push_back(0);
        return static_cast<int>(m_t.size()) - 1;
    }

    void touch(int t) {
        if (m_stamp[t] != m_round) {
            m_stamp[t] = m_round;
            m_dirty.push_back(t);
        }
    }

    void insert(int ti, int g) {
        m_round++;
        m_dirty.clear();
        int gi = static_cast<int>(g % m_nc), gJ = static_cast<int>(g / m_nc);
        const Tri t0 = m_t[ti];
        i64 w[3];
        for (int k = 0; k < 3; ++k) w[k] = orient(t0.v[(k + 1) % 3], t0.v[(k + 2) % 3], gi, gJ);
        int p = addVertex(gi, gJ);
        int onEdge = -1;
        for (int k = 0; k < 3; ++k)
            if (w[k] == 0) onEdge = k;
        std::vector<int> legal;
        if (onEdge < 0) {
            int a = t0.v[0], b = t0.v[1], c = t0.v[2];
            int na = t0.n[0], nb = t0.n[1], nc = t0.n[2];
            int t1 = ti;
            int t2 = newTri(makeTri(p, c, a, nb, -1, t1));
            int t3 = newTri(makeTri(p, a, b, nc, t1, t2));
            m_t[t2].n[1] = t3;
            m_t[t1] = makeTri(p, b, c, na, t2, t3);
            replaceNeighbour(nb, ti, t2);
            replaceNeighbour(nc, ti, t3);
            legal = {t1, t2, t3};
            m_triCount += 2;
        } else {
            int k = onEdge;
            int a = t0.v[k], b = t0.v[(k + 1) % 3], c = t0.v[(k + 2) % 3];
            int nb = t0.n[(k + 1) % 3], nc = t0.n[(k + 2) % 3];
            int u = t0.n[k];
            if (u >= 0) {
                const Tri u0 = m_t[u];
                int j = 0;
                while (u0.n[j] != ti) ++j;
                int d = u0.v[j];
                int nuc = u0.n[(j + 1) % 3], nub = u0.n[(j + 2) % 3];
                int A1 = ti, B1 = u;
                int A2 = newTri(Tri{}), B2 = newTri(Tri{});
                m_t[A1] = makeTri(p, c, a, nb, A2, B2);
                m_t[A2] = makeTri(p, a, b, nc, B1, A1);
                m_t[B1] = makeTri(p, b, d, nuc, B2, A2);
                m_t[B2] = makeTri(p, d, c, nub, A1, B1);
                replaceNeighbour(nc, ti, A2);
                replaceNeighbour(nub, u, B2);
                legal = {A1, A2, B1, B2};
                m_triCount += 2;
            } else {
                int A1 = ti;
                int A2 = newTri(Tri{});
                m_t[A1] = makeTri(p, c, a, nb, A2, -1);
                m_t[A2] = makeTri(p, a, b, nc, -1, A1);
                replaceNeighbour(nc, ti, A2);
                legal = {A1, A2};
                m_triCount += 1;
            }
        }
        // Versions of reused slots must move on so stale heap entries die.
        for (int t : legal) touch(t);
        std::vector<int> stack(legal.rbegin(), legal.rend());
        while (!stack.empty()) {
            int t = stack.back();
            stack.pop_back();
            int u = m_t[t].n[0];
            if (u < 0) continue;
            int j = 0;
            while (m_t[u].n[j] != t) ++j;
            int d = m_t[u].v[j];
            int pp = m_t[t].v[0], b = m_t[t].v[1], c = m_t[t].v[2];
            if (!inCircle(pp, b, c, d)) continue;
            int ntb = m_t[t].n[1], ntc = m_t[t].n[2];
            int nuc = m_t[u].n[(j + 1) % 3], nub = m_t[u].n[(j + 2) % 3];
            m_t[t] = makeTri(pp, b, d, nuc, u, ntc);
            m_t[u] = makeTri(pp, d, c, nub, ntb, t);
            replaceNeighbour(nuc, u, t);
            replaceNeighbour(ntb, t, u);
            touch(t);
            touch(u);
            stack.push_back(t);
            stack.push_back(u);
        }
        for (int t : m_dirty) rescan(t);
    }

    const Raster& m_dem;
    const std::vector<char>& m_corr;
    int m_nc = 0, m_nr = 0;
    std::vector<double> m_z;
    std::vector<int> m_vertexOf, m_vx, m_vy;
    std::vector<Tri> m_t;
    std::vector<int> m_stamp, m_dirty;
    int m_round = 0;
    int m_triCount = 0;
    std::priority_queue<HeapItem> m_heap, m_heapCorr;
};

}  // namespace

TinResult meshDemGreedy(const Raster& dem, const TinOptions& opt) {
    if (dem.cols() < 2 || dem.rows() < 2) throw IoError("dem", "the DEM needs at least 2 x 2 cells to mesh");
    if (dem.cols() > 20000 || dem.rows() > 20000)
        throw IoError("dem", "the DEM is larger than 20,000 cells a side", "crop it with terrain.ingest.domain");
    if (opt.targetTriangles < 2) throw ConfigError("", "terrain.mesh.target_triangles", "must be at least 2");
    const long full = 2L * (dem.cols() - 1) * (dem.rows() - 1);
    if (opt.targetTriangles > full)
        throw ConfigError("", "terrain.mesh.target_triangles",
                          "asks for " + std::to_string(opt.targetTriangles) + " triangles but the full-resolution grid has only " +
                              std::to_string(full),
                          "lower target_triangles or use a finer DEM");
    std::vector<char> corridor;
    bool useCorridor = !opt.corridor.empty() && opt.corridorBufferM > 0 && opt.corridorMaxErrorM > 0;
    if (useCorridor) {
        Polyline path(opt.corridor);
        corridor.assign(static_cast<std::size_t>(dem.cols()) * dem.rows(), 0);
        for (int J = 0; J < dem.rows(); ++J)
            for (int i = 0; i < dem.cols(); ++i) {
                int row = dem.rows() - 1 - J;
                if (path.project({dem.cellCenterX(i), dem.cellCenterY(row)}).distance <= opt.corridorBufferM)
                    corridor[static_cast<std::size_t>(J) * dem.cols() + i] = 1;
            }
    }
    Greedy g(dem, corridor);
    // Samples within a micrometre are exact; a planar DEM stops at two triangles.
    const double exact = 1e-6;
    // Corridor samples above their bound go first at every step, so flips caused by inserts
    // elsewhere cannot leave the corridor worse than its bound; after the target is reached any
    // violation the last inserts left is fixed (a handful of extra triangles at most).
    while (g.triangles() < opt.targetTriangles) {
        if (useCorridor && g.step(true, opt.corridorMaxErrorM)) continue;
        if (!g.step(false, exact)) break;
    }
    if (useCorridor) {
        while (g.step(true, opt.corridorMaxErrorM)) {
        }
    }
    TinResult r = g.result(dem.minX(), dem.minY(), dem.cellSize());
    if (useCorridor) r.corridorBoundMet = r.corridorMaxErrorM <= opt.corridorMaxErrorM + 1e-9;
    return r;
}

void assignSurfaceIds(TinResult& tin, const Raster& surfaceClass) {
    auto& m = tin.mesh;
    m.surfaceIds.resize(m.triangles.size());
    for (std::size_t k = 0; k < m.triangles.size(); ++k) {
        const auto& t = m.triangles[k];
        Eigen::Vector3d c = (m.vertices[t[0]] + m.vertices[t[1]] + m.vertices[t[2]]) / 3.0;
        double x = c.x() + tin.originX, y = c.y() + tin.originY;
        int col = static_cast<int>(std::floor((x - surfaceClass.originX()) / surfaceClass.cellSize()));
        int row = static_cast<int>(std::floor((surfaceClass.originY() - y) / surfaceClass.cellSize()));
        std::int32_t id = static_cast<std::int32_t>(SurfaceId::Other);
        if (col >= 0 && row >= 0 && col < surfaceClass.cols() && row < surfaceClass.rows()) {
            double v = surfaceClass.at(col, row);
            if (!std::isnan(v) && v >= 0 && v < kSurfaceIdCount) id = static_cast<std::int32_t>(v);
        }
        m.surfaceIds[k] = id;
    }
}

void assignSurfaceIdsBySlope(TinResult& tin, double steepDeg) {
    auto& m = tin.mesh;
    m.surfaceIds.resize(m.triangles.size());
    const double cosSteep = std::cos(steepDeg * M_PI / 180.0);
    for (std::size_t k = 0; k < m.triangles.size(); ++k) {
        const auto& t = m.triangles[k];
        Eigen::Vector3d n = (m.vertices[t[1]] - m.vertices[t[0]]).cross(m.vertices[t[2]] - m.vertices[t[0]]).normalized();
        m.surfaceIds[k] = static_cast<std::int32_t>(n.z() < cosSteep ? SurfaceId::ValleySide : SurfaceId::ValleyFloor);
    }
}

}  // namespace rockslide
