// The greedy-insertion TIN on the Wenjiagou reconstruction: triangle count, exact vertical
// error (re-measured here by locating every DEM sample in the mesh), validity of the
// triangulation, surface ids, corridor refinement and speed.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <set>

#include <Eigen/Geometry>

#include "pipeline/Errors.hpp"
#include "terrain/MeshIo.hpp"
#include "terrain/TinMesher.hpp"
#include "terrain/WenjiagouSite.hpp"

using namespace rockslide;

namespace {

const SiteData& site() {
    static SiteData s = WenjiagouSite().generate();
    return s;
}

// Max and RMS of |z_dem - z_mesh| over the DEM's samples, each located by brute force in a
// bucket grid of the triangles (independent of the mesher's own bookkeeping).
std::pair<double, double> measureErrors(const TinResult& tin, const Raster& dem, int* uncovered) {
    const auto& m = tin.mesh;
    const double cs = dem.cellSize();
    std::map<std::pair<int, int>, std::vector<int>> buckets;
    const double B = 10 * cs;
    for (std::size_t k = 0; k < m.triangles.size(); ++k) {
        double x0 = 1e18, x1 = -1e18, y0 = 1e18, y1 = -1e18;
        for (int v : m.triangles[k]) {
            x0 = std::min(x0, m.vertices[v].x());
            x1 = std::max(x1, m.vertices[v].x());
            y0 = std::min(y0, m.vertices[v].y());
            y1 = std::max(y1, m.vertices[v].y());
        }
        for (int bx = int(std::floor(x0 / B)); bx <= int(std::floor(x1 / B)); ++bx)
            for (int by = int(std::floor(y0 / B)); by <= int(std::floor(y1 / B)); ++by) buckets[{bx, by}].push_back(int(k));
    }
    double maxE = 0, sum2 = 0;
    int n = 0;
    *uncovered = 0;
    for (int r = 0; r < dem.rows(); ++r)
        for (int c = 0; c < dem.cols(); ++c) {
            double x = dem.cellCenterX(c) - tin.originX, y = dem.cellCenterY(r) - tin.originY;
            const auto& cand = buckets[{int(std::floor(x / B)), int(std::floor(y / B))}];
            bool found = false;
            for (int k : cand) {
                const auto& t = m.triangles[k];
                const auto &a = m.vertices[t[0]], &b = m.vertices[t[1]], &cc = m.vertices[t[2]];
                double area = (b.x() - a.x()) * (cc.y() - a.y()) - (b.y() - a.y()) * (cc.x() - a.x());
                double w0 = ((b.x() - x) * (cc.y() - y) - (b.y() - y) * (cc.x() - x)) / area;
                double w1 = ((cc.x() - x) * (a.y() - y) - (cc.y() - y) * (a.x() - x)) / area;
                double w2 = 1 - w0 - w1;
                if (w0 < -1e-9 || w1 < -1e-9 || w2 < -1e-9) continue;
                double z = w0 * a.z() + w1 * b.z() + w2 * cc.z();
                double e = std::abs(dem.at(c, r) - z);
                maxE = std::max(maxE, e);
                sum2 += e * e;
                n++;
                found = true;
                break;
            }
            if (!found) (*uncovered)++;
        }
    return {maxE, std::sqrt(sum2 / std::max(n, 1))};
}

}  // namespace

TEST(TerrainTinMesher, PaperTriangleCountWithExactReportedErrorInSeconds) {
    const Raster& dem = site().dem;
    auto t0 = std::chrono::steady_clock::now();
    TinResult tin = meshDemGreedy(dem, {});
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << "mesh " << tin.mesh.triangles.size() << " triangles, " << tin.mesh.vertices.size() << " vertices in " << seconds
              << " s; max error " << tin.maxErrorM << " m, rms " << tin.rmsErrorM << " m\n";
    EXPECT_NEAR(double(tin.mesh.triangles.size()), 13146.0, 0.01 * 13146);
    EXPECT_LT(seconds, 10.0);
    int uncovered = 0;
    auto [maxE, rms] = measureErrors(tin, dem, &uncovered);
    EXPECT_EQ(uncovered, 0);
    EXPECT_NEAR(maxE, tin.maxErrorM, 1e-6);
    EXPECT_NEAR(rms, tin.rmsErrorM, 1e-6);
    EXPECT_EQ(tin.samples, dem.cols() * dem.rows());
    // The simplification keeps the steep 30 m terrain within a few metres.
    EXPECT_LT(tin.maxErrorM, 15.0);
    EXPECT_LT(tin.rmsErrorM, 2.0);
}

TEST(TerrainTinMesher, ValidTriangulationNormalsUpNoDegenerates) {
    const Raster& dem = site().dem;
    TinResult tin = meshDemGreedy(dem, {});
    const auto& m = tin.mesh;
    std::map<std::pair<int, int>, int> edges;
    double total = 0, minArea = 1e18;
    for (const auto& t : m.triangles) {
        const auto &a = m.vertices[t[0]], &b = m.vertices[t[1]], &c = m.vertices[t[2]];
        Eigen::Vector3d n = (b - a).cross(c - a);
        EXPECT_GT(n.z(), 0.0);  // counter-clockwise from above: normal up
        minArea = std::min(minArea, 0.5 * n.z());
        total += 0.5 * n.z();
        for (int k = 0; k < 3; ++k) {
            int u = t[k], v = t[(k + 1) % 3];
            int& uses = edges[std::make_pair(u, v)];
            uses++;
            EXPECT_EQ(uses, 1) << "directed edge used twice: flipped or overlapping triangles";
        }
    }
    // Conforming: every interior edge is shared by exactly two triangles, opposite directions;
    // the hull is the rectangle of sample centres.
    double hull = (dem.cols() - 1) * (dem.rows() - 1) * dem.cellSize() * dem.cellSize();
    EXPECT_NEAR(total, hull, 1e-6 * hull);
    EXPECT_GE(minArea, 0.5 * dem.cellSize() * dem.cellSize() - 1e-6);  // grid vertices: >= half a cell
    std::set<int> used;
    for (const auto& t : m.triangles) used.insert(t.begin(), t.end());
    EXPECT_EQ(used.size(), m.vertices.size());
    // Vertices in the LOCAL frame: inside [0, width] x [0, height].
    for (const auto& v : m.vertices) {
        EXPECT_GE(v.x(), 0.0);
        EXPECT_LE(v.x(), dem.maxX() - dem.minX());
        EXPECT_GE(v.y(), 0.0);
        EXPECT_LE(v.y(), dem.maxY() - dem.minY());
    }
    EXPECT_DOUBLE_EQ(tin.originX, dem.minX());
    EXPECT_DOUBLE_EQ(tin.originY, dem.minY());
}

TEST(TerrainTinMesher, SurfaceIdsCoverEveryTriangle) {
    TinResult tin = meshDemGreedy(site().dem, {});
    assignSurfaceIds(tin, site().surfaceClass);
    ASSERT_EQ(tin.mesh.surfaceIds.size(), tin.mesh.triangles.size());
    std::map<int, int> count;
    for (int id : tin.mesh.surfaceIds) {
        EXPECT_GE(id, 0);
        EXPECT_LT(id, kSurfaceIdCount);
        count[id]++;
    }
    for (SurfaceId s : {SurfaceId::SlipSurface, SurfaceId::SourceSlope, SurfaceId::ValleyFloor, SurfaceId::ValleySide,
                        SurfaceId::DepositZone, SurfaceId::RiverValley, SurfaceId::Other})
        EXPECT_GT(count[int(s)], 0) << surfaceIdName(s);
    // Slip-surface triangles lie on the source's slip plane: most of their area dips 32 deg
    // (those straddling the crown or lateral scarps are steeper).
    double onPlane = 0, total = 0;
    for (std::size_t k = 0; k < tin.mesh.triangles.size(); ++k) {
        if (tin.mesh.surfaceIds[k] != int(SurfaceId::SlipSurface)) continue;
        const auto& t = tin.mesh.triangles[k];
        const auto& v = tin.mesh.vertices;
        Eigen::Vector3d n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
        double area = 0.5 * n.z();
        double dip = std::acos(n.normalized().z()) * 180 / M_PI;
        total += area;
        if (std::abs(dip - 32.0) < 1.0) onPlane += area;
    }
    EXPECT_GT(onPlane / total, 0.85);
    std::cout << "surface ids:";
    for (auto [id, n] : count) std::cout << " " << surfaceIdName(SurfaceId(id)) << "=" << n;
    std::cout << "\n";
}

TEST(TerrainTinMesher, CorridorRefinementMeetsItsBound) {
    TinOptions opt;
    opt.corridor = site().path;
    opt.corridorBufferM = 150.0;
    opt.corridorMaxErrorM = 0.2;
    TinResult tin = meshDemGreedy(site().dem, opt);
    TinOptions measureOnly = opt;
    measureOnly.corridorMaxErrorM = 1e9;  // the corridor is measured but gets no extra samples
    TinResult plain = meshDemGreedy(site().dem, measureOnly);
    std::cout << "corridor: max error inside " << tin.corridorMaxErrorM << " m over " << tin.corridorSamples
              << " samples, overall max " << tin.maxErrorM << " (without refinement: inside " << plain.corridorMaxErrorM << ", overall " << plain.maxErrorM << ")\n";
    EXPECT_TRUE(tin.corridorBoundMet);
    EXPECT_LE(tin.corridorMaxErrorM, 0.2);
    EXPECT_GT(plain.corridorMaxErrorM, 0.2);  // so the refinement did something
    EXPECT_GT(tin.corridorSamples, 1000);
    EXPECT_NEAR(double(tin.mesh.triangles.size()), 13146.0, 0.01 * 13146);
}

TEST(TerrainTinMesher, MoreTrianglesLessError) {
    TinOptions a, b;
    a.targetTriangles = 3000;
    b.targetTriangles = 20000;
    TinResult ta = meshDemGreedy(site().dem, a), tb = meshDemGreedy(site().dem, b);
    EXPECT_GT(ta.rmsErrorM, tb.rmsErrorM);
    EXPECT_GE(ta.maxErrorM, tb.maxErrorM);
    EXPECT_NEAR(double(ta.mesh.triangles.size()), 3000.0, 30.0);
}

TEST(TerrainTinMesher, ExactSurfacesNeedFewTrianglesAndErrorsAreRefused) {
    // A plane is represented exactly by the two corner triangles.
    Raster plane(50, 40, 1000.0, 5000.0, 10.0);
    for (int r = 0; r < 40; ++r)
        for (int c = 0; c < 50; ++c) plane.at(c, r) = 100 + 0.3 * c - 0.2 * r;
    TinOptions few;
    few.targetTriangles = 1000;
    TinResult t = meshDemGreedy(plane, few);
    EXPECT_EQ(t.mesh.triangles.size(), 2u);
    EXPECT_LT(t.maxErrorM, 1e-9);
    TinOptions tooMany;
    tooMany.targetTriangles = 2 * 49 * 39 + 1;
    EXPECT_THROW(meshDemGreedy(plane, tooMany), ConfigError);
    plane.at(3, 3) = std::nan("");
    EXPECT_THROW(meshDemGreedy(plane, few), IoError);
}

TEST(TerrainTinMesher, VtpIsWellFormedPolyData) {
    TinResult tin = meshDemGreedy(site().dem, {});
    assignSurfaceIds(tin, site().surfaceClass);
    auto path = std::filesystem::temp_directory_path() / ("rockslide_mesh_" + std::to_string(::getpid()) + ".vtp");
    writeMeshVtp(tin, path, {32648, {{"rockslide_stage", "test"}}});
    std::ifstream f(path);
    std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    std::filesystem::remove(path);
    EXPECT_NE(text.find("NumberOfPolys=\"" + std::to_string(tin.mesh.triangles.size()) + "\""), std::string::npos);
    EXPECT_NE(text.find("NumberOfPoints=\"" + std::to_string(tin.mesh.vertices.size()) + "\""), std::string::npos);
    EXPECT_NE(text.find("Name=\"surface_id\""), std::string::npos);
    EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
}
