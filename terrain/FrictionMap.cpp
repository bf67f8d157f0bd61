#include "terrain/FrictionMap.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <memory>

#include "pipeline/Errors.hpp"
#include "terrain/GdalSupport.hpp"
#include "terrain/VectorFile.hpp"

namespace rockslide {
namespace {

using gdal::DatasetPtr;
using Pt = std::array<double, 2>;

// Signed area of a ring (shoelace; counter-clockwise positive).
double ringArea(const std::vector<Pt>& r) {
    double a = 0.0;
    for (std::size_t k = 0, n = r.size(); k < n; ++k) {
        const Pt& p = r[k];
        const Pt& q = r[(k + 1) % n];
        a += p[0] * q[1] - q[0] * p[1];
    }
    return 0.5 * a;
}

// The part of a ring on the left of the directed line a -> b (Sutherland-Hodgman, one edge).
std::vector<Pt> clipHalfPlane(const std::vector<Pt>& in, const Pt& a, const Pt& b) {
    std::vector<Pt> out;
    if (in.empty()) return out;
    auto side = [&](const Pt& p) { return (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]); };
    for (std::size_t k = 0, n = in.size(); k < n; ++k) {
        const Pt& p = in[k];
        const Pt& q = in[(k + 1) % n];
        const double sp = side(p), sq = side(q);
        if (sp >= 0.0) out.push_back(p);
        if ((sp >= 0.0) != (sq >= 0.0)) {
            const double t = sp / (sp - sq);
            out.push_back({p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])});
        }
    }
    return out;
}

// Area of a ring (any simple polygon, either orientation) inside a counter-clockwise convex
// polygon: the ring clipped by each of its edges (exact for a convex clip region, also for a
// concave subject: the clipped ring may have degenerate edges, its area is right). Both are
// shifted to the clip polygon's first corner first: map coordinates are ~1e6 m, and the
// shoelace sum of their products would lose half the digits.
double areaInside(const std::vector<Pt>& ring, const std::vector<Pt>& convexCcw) {
    const Pt o = convexCcw[0];
    auto shift = [&o](std::vector<Pt> v) {
        for (Pt& p : v) p = {p[0] - o[0], p[1] - o[1]};
        return v;
    };
    const std::vector<Pt> clip = shift(convexCcw);
    std::vector<Pt> r = shift(ring);
    for (std::size_t k = 0, n = clip.size(); k < n && !r.empty(); ++k)
        r = clipHalfPlane(r, clip[k], clip[(k + 1) % n]);
    return r.size() < 3 ? 0.0 : std::abs(ringArea(r));
}

std::vector<Pt> ccwTriangle(const std::array<Pt, 3>& t) {
    std::vector<Pt> r(t.begin(), t.end());
    if (ringArea(r) < 0.0) std::swap(r[1], r[2]);
    return r;
}

std::string crsFailure() {
    return "its coordinate reference system cannot be read";
}

}  // namespace

double FrictionMap::clippedArea(const std::array<std::array<double, 2>, 3>& tri, double x0, double y0, double x1,
                                double y1) {
    return areaInside(ccwTriangle(tri), {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}});
}

FrictionMap FrictionMap::open(const std::filesystem::path& path, int targetEpsg, const std::string& attribute) {
    gdal::ensureInitialised();
    const std::string f = path.string();
    const std::string fix = "give a GeoTIFF of friction or GeoJSON/GeoPackage polygons with a '" + attribute +
                            "' attribute, with a CRS (e.g. gdal_edit.py -a_srs EPSG:32648 / ogr2ogr -a_srs)";
    std::error_code ec;
    if (!std::filesystem::is_regular_file(path, ec)) throw IoError(f, "friction map not found", fix);
    OGRSpatialReference target;
    if (target.importFromEPSG(targetEpsg) != OGRERR_NONE)
        throw IoError(f, fmt::format("the mesh's EPSG code {} is unknown", targetEpsg), "rebuild the terrain mesh");
    target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    gdal::takeLastError();
    DatasetPtr ds(static_cast<GDALDataset*>(
        GDALOpenEx(f.c_str(), GDAL_OF_RASTER | GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
    if (!ds) throw IoError(f, "not a raster or vector file GDAL can read: " + gdal::takeLastError(), fix);
    FrictionMap map;
    map.m_path = path;
    if (ds->GetRasterCount() >= 1) {
        map.m_isRaster = true;
        const OGRSpatialReference* srs = ds->GetSpatialRef();
        if (!srs || srs->IsEmpty()) throw IoError(f, crsFailure(), fix);
        // Into the target CRS at the map's own resolution (GDAL's suggested grid), nearest
        // neighbour: the zones' values are kept, not blended.
        char* wkt = nullptr;
        target.exportToWkt(&wkt);
        std::vector<std::string> args = {"-of", "MEM", "-t_srs", wkt ? wkt : "", "-r", "near", "-dstnodata", "nan",
                                         "-ot", "Float64"};
        CPLFree(wkt);
        gdal::DatasetPtr warped = gdal::warp(ds.get(), std::move(args));
        if (!warped)
            throw IoError(f, "cannot be reprojected to EPSG:" + std::to_string(targetEpsg) + ": " + gdal::takeLastError(),
                          fix);
        double gt[6];
        warped->GetGeoTransform(gt);
        if (gt[2] != 0.0 || gt[4] != 0.0 || !(gt[1] > 0.0) || std::abs(gt[1] + gt[5]) > 1e-6 * gt[1])
            throw IoError(f, "reprojection gave a rotated or non-square grid", "resample the map to a north-up grid");
        const int nc = warped->GetRasterXSize(), nr = warped->GetRasterYSize();
        map.m_raster = Raster(nc, nr, gt[0], gt[3], gt[1]);
        if (warped->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, nc, nr, map.m_raster.data().data(), nc, nr, GDT_Float64,
                                               0, 0, nullptr) != CE_None)
            throw IoError(f, "reading the reprojected map failed: " + gdal::takeLastError(), fix);
        // The source's nodata became NaN (-dstnodata nan); check the values.
        for (double v : map.m_raster.data())
            if (!std::isnan(v) && !(v >= 0.0 && v <= 10.0))
                throw IoError(f, fmt::format("holds the friction {} (outside [0, 10])", v),
                              "friction coefficients are >= 0; declare other values nodata");
        return map;
    }
    if (ds->GetLayerCount() < 1) throw IoError(f, "holds neither a raster band nor a vector layer", fix);
    ds.reset();
    char* targetWkt = nullptr;
    target.exportToWkt(&targetWkt);
    const std::string wkt = targetWkt ? targetWkt : "";
    CPLFree(targetWkt);
    const VectorLayer layer = readVectorLayer(path, wkt, fix);
    if (!layer.hasField(attribute)) throw IoError(f, "has no attribute '" + attribute + "'", fix);
    for (const VectorFeature& vf : layer.features) {
        const nlohmann::json& v = vf.properties[attribute];
        if (v.is_null()) throw IoError(f, fmt::format("feature {} has no '{}' value", vf.fid, attribute), fix);
        if (vf.polygons.empty()) throw IoError(f, fmt::format("feature {} is not a polygon", vf.fid), fix);
        double mu = std::nan("");
        if (v.is_number()) {
            mu = v.get<double>();
        } else {
            try {
                mu = std::stod(v.get<std::string>());
            } catch (const std::exception&) {
            }
        }
        if (!(mu >= 0.0 && mu <= 10.0))
            throw IoError(f, fmt::format("feature {} has the friction {} (outside [0, 10])", vf.fid, v.dump()), fix);
        Zone z;
        z.mu = mu;
        z.minX = vf.minX, z.minY = vf.minY, z.maxX = vf.maxX, z.maxY = vf.maxY;
        for (const auto& polygon : vf.polygons) {
            z.partStart.push_back(static_cast<int>(z.rings.size()));
            for (const auto& ring : polygon) z.rings.push_back(ring);
        }
        z.partStart.push_back(static_cast<int>(z.rings.size()));
        map.m_zones.push_back(std::move(z));
    }
    if (map.m_zones.empty()) throw IoError(f, "holds no polygon", fix);
    return map;
}

std::vector<double> FrictionMap::sampleTriangles(const std::vector<Eigen::Vector3d>& vertices,
                                                 const std::vector<std::array<std::int32_t, 3>>& triangles,
                                                 const std::vector<double>& fallback) const {
    std::vector<double> mu(triangles.size());
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        std::array<Pt, 3> tri;
        for (int a = 0; a < 3; ++a) tri[a] = {vertices[triangles[t][a]].x(), vertices[triangles[t][a]].y()};
        const std::vector<Pt> ccw = ccwTriangle(tri);
        const double area = areaInside(ccw, ccw);
        if (!(area > 0.0)) {  // vertical (no footprint): the map at its centroid's cell, else the fallback
            mu[t] = fallback[t];
            continue;
        }
        const double x0 = std::min({tri[0][0], tri[1][0], tri[2][0]}), x1 = std::max({tri[0][0], tri[1][0], tri[2][0]});
        const double y0 = std::min({tri[0][1], tri[1][1], tri[2][1]}), y1 = std::max({tri[0][1], tri[1][1], tri[2][1]});
        double covered = 0.0, sum = 0.0;
        if (m_isRaster) {
            const Raster& r = m_raster;
            const double h = r.cellSize();
            const int c0 = std::max(0, static_cast<int>(std::floor((x0 - r.originX()) / h)));
            const int c1 = std::min(r.cols() - 1, static_cast<int>(std::floor((x1 - r.originX()) / h)));
            const int r0 = std::max(0, static_cast<int>(std::floor((r.originY() - y1) / h)));
            const int r1 = std::min(r.rows() - 1, static_cast<int>(std::floor((r.originY() - y0) / h)));
            for (int row = r0; row <= r1; ++row)
                for (int col = c0; col <= c1; ++col) {
                    const double v = r.at(col, row);
                    if (std::isnan(v)) continue;
                    const double cx0 = r.originX() + col * h, cy1 = r.originY() - row * h;
                    const double a = areaInside({{cx0, cy1 - h}, {cx0 + h, cy1 - h}, {cx0 + h, cy1}, {cx0, cy1}}, ccw);
                    covered += a;
                    sum += a * v;
                }
        } else {
            for (const Zone& z : m_zones) {
                if (z.maxX < x0 || z.minX > x1 || z.maxY < y0 || z.minY > y1) continue;
                double a = 0.0;
                for (std::size_t part = 0; part + 1 < z.partStart.size(); ++part)
                    for (int k = z.partStart[part]; k < z.partStart[part + 1]; ++k) {
                        const double ak = areaInside(z.rings[k], ccw);
                        a += k == z.partStart[part] ? ak : -ak;  // outer ring, then holes
                    }
                covered += a;
                sum += a * z.mu;
            }
        }
        covered = std::min(covered, area);
        mu[t] = (sum + (area - covered) * fallback[t]) / area;
    }
    return mu;
}

Raster FrictionMap::onGrid(const Raster& like, const std::vector<Eigen::Vector3d>& vertices,
                           const std::vector<std::array<std::int32_t, 3>>& triangles, const std::vector<double>& mu) {
    Raster out = like.likeThis(std::nan(""));
    const double h = like.cellSize();
    for (std::size_t t = 0; t < triangles.size(); ++t) {
        const Eigen::Vector3d& a = vertices[triangles[t][0]];
        const Eigen::Vector3d& b = vertices[triangles[t][1]];
        const Eigen::Vector3d& c = vertices[triangles[t][2]];
        const double det = (b.x() - a.x()) * (c.y() - a.y()) - (c.x() - a.x()) * (b.y() - a.y());
        if (det == 0.0) continue;
        const double x0 = std::min({a.x(), b.x(), c.x()}), x1 = std::max({a.x(), b.x(), c.x()});
        const double y0 = std::min({a.y(), b.y(), c.y()}), y1 = std::max({a.y(), b.y(), c.y()});
        const int c0 = std::max(0, static_cast<int>(std::ceil((x0 - like.originX()) / h - 0.5)));
        const int c1 = std::min(like.cols() - 1, static_cast<int>(std::floor((x1 - like.originX()) / h - 0.5)));
        const int r0 = std::max(0, static_cast<int>(std::ceil((like.originY() - y1) / h - 0.5)));
        const int r1 = std::min(like.rows() - 1, static_cast<int>(std::floor((like.originY() - y0) / h - 0.5)));
        for (int row = r0; row <= r1; ++row)
            for (int col = c0; col <= c1; ++col) {
                const double px = like.cellCenterX(col), py = like.cellCenterY(row);
                const double l1 = ((b.x() - px) * (c.y() - py) - (c.x() - px) * (b.y() - py)) / det;
                const double l2 = ((c.x() - px) * (a.y() - py) - (a.x() - px) * (c.y() - py)) / det;
                const double l3 = 1.0 - l1 - l2;
                if (l1 >= 0.0 && l2 >= 0.0 && l3 >= 0.0) out.at(col, row) = mu[t];
            }
    }
    return out;
}

}  // namespace rockslide
