#include "terrain/UserSite.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include <fmt/format.h>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Log.hpp"
#include "terrain/FlowPath.hpp"
#include "terrain/GeoJson.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/RasterReproject.hpp"
#include "terrain/TerrainAnalysis.hpp"
#include "terrain/TriMesh.hpp"
#include "terrain/VectorFile.hpp"

namespace rockslide {

namespace {

// Monitoring particles per part when the release has no monitors attribute.
constexpr double kDefaultMonitors = 5;

std::string extentText(double x0, double y0, double x1, double y1) {
    return fmt::format("x {:.1f}..{:.1f}, y {:.1f}..{:.1f}", x0, x1, y0, y1);
}
std::string demExtent(const Raster& dem) { return extentText(dem.minX(), dem.minY(), dem.maxX(), dem.maxY()); }

// One release part as read: its polygon and the attributes it carries.
struct ReleasePart {
    std::string value;  // the part attribute's value (or the feature's position) as text
    double order = 0;   // numeric value for sorting, else its first appearance
    std::vector<std::vector<Point2>> rings;  // exterior ring, no holes (checked)
    long long fid = 0;
    nlohmann::json properties;
};

std::string valueText(const nlohmann::json& v) {
    if (v.is_string()) return v.get<std::string>();
    if (v.is_number_integer()) return std::to_string(v.get<long long>());
    if (v.is_number()) return fmt::format("{:g}", v.get<double>());
    return "";
}

// A number attribute of a part, or `fallback` when the layer has no such field or the value is null.
double numberAttribute(const ReleasePart& p, const std::string& field, double fallback, const std::string& file,
                       const std::string& key) {
    if (!p.properties.contains(field) || p.properties[field].is_null()) return fallback;
    const auto& v = p.properties[field];
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) {
        try {
            std::size_t used = 0;
            const double d = std::stod(v.get<std::string>(), &used);
            if (used == v.get<std::string>().size()) return d;
        } catch (const std::exception&) {
        }
    }
    throw IoError(file, fmt::format("feature {}: attribute '{}' is '{}', not a number", p.fid, field, valueText(v)),
                  "give a number (or leave it empty), or set " + key);
}

std::vector<ReleasePart> readRelease(const UserSiteSpec& spec, const Raster& dem) {
    const std::string key = spec.keyPrefix + ".release";
    const std::string fix = "give the release as polygons (GeoJSON, GeoPackage or Shapefile) in any CRS, in " + key;
    const VectorLayer layer = readVectorLayer(spec.release, dem.crsWkt(), fix, spec.releaseLayer);
    const std::string f = layer.file;
    const bool byField = layer.hasField(spec.partField);
    std::vector<ReleasePart> parts;
    std::map<std::string, std::size_t> index;
    for (const VectorFeature& vf : layer.features) {
        if (vf.polygons.empty())
            throw IoError(f, fmt::format("feature {} is not a polygon", vf.fid), fix);
        if (vf.polygons.size() > 1 || vf.polygons[0].size() > 1)
            throw IoError(f, fmt::format("feature {} is a multi-polygon or has a hole", vf.fid),
                          "give each release part as one simple polygon (holes and islands are not supported)");
        if (vf.minX < dem.minX() || vf.maxX > dem.maxX() || vf.minY < dem.minY() || vf.maxY > dem.maxY()) {
            const bool outside = vf.maxX <= dem.minX() || vf.minX >= dem.maxX() || vf.maxY <= dem.minY() || vf.minY >= dem.maxY();
            throw IoError(f,
                          fmt::format("feature {} lies {} the DEM: the polygon spans {} in the DEM's CRS, the DEM {}",
                                      vf.fid, outside ? "outside" : "partly outside",
                                      extentText(vf.minX, vf.minY, vf.maxX, vf.maxY), demExtent(dem)),
                          "give the release of this DEM's slope (or a DEM that covers it), in " + key);
        }
        const double area = std::abs(polygonArea(vf.polygons[0][0]));
        if (!(area > 0.0))
            throw IoError(f, fmt::format("feature {} has zero area", vf.fid), "draw the release as a polygon with an area");
        std::string value = byField ? valueText(vf.properties[spec.partField]) : std::to_string(parts.size() + 1);
        if (byField && value.empty())
            throw IoError(f, fmt::format("feature {} has no '{}' value", vf.fid, spec.partField),
                          "give every polygon its part, or set " + spec.keyPrefix + ".part_field");
        if (index.count(value))
            throw IoError(f,
                          fmt::format("features {} and {} are both part '{}'", parts[index[value]].fid, vf.fid, value),
                          "give each part one polygon (merge them: ogr2ogr -dialect sqlite -sql \"SELECT "
                          "ST_Union(geometry), part FROM layer GROUP BY part\")");
        ReleasePart p;
        p.value = value;
        p.rings = vf.polygons[0];
        p.fid = vf.fid;
        p.properties = vf.properties;
        const auto& v = byField ? vf.properties[spec.partField] : nlohmann::json(parts.size() + 1);
        p.order = v.is_number() ? v.get<double>() : static_cast<double>(parts.size());
        index[value] = parts.size();
        parts.push_back(std::move(p));
    }
    if (parts.empty()) throw IoError(f, "holds no polygon", fix);
    // Numeric part values in ascending order (a user's 1, 2, 3 stay parts 1, 2, 3); text ones as given.
    std::stable_sort(parts.begin(), parts.end(), [](const ReleasePart& a, const ReleasePart& b) { return a.order < b.order; });
    return parts;
}

// The profile lines: the user's, or three sections across the path at 1/4, 1/2 and 3/4 of its
// length, each as wide as a quarter of the path on either side, clipped to the DEM.
std::vector<SitePoint> readPoints(const UserSiteSpec& spec, const Raster& dem) {
    std::vector<SitePoint> out;
    if (!spec.points) return out;
    const std::string key = spec.keyPrefix + ".points";
    const std::string fix = "give monitoring points (Point or MultiPoint features, an optional 'name') in " + key;
    const VectorLayer layer = readVectorLayer(*spec.points, dem.crsWkt(), fix);
    for (const VectorFeature& vf : layer.features) {
        if (vf.points.empty() || !vf.lines.empty() || !vf.polygons.empty())
            throw IoError(layer.file, fmt::format("feature {} is not a point", vf.fid), fix);
        const std::string base = vf.properties.contains("name") ? valueText(vf.properties["name"]) : "";
        for (std::size_t k = 0; k < vf.points.size(); ++k) {
            const Point2& q = vf.points[k];
            std::string name = base.empty() ? fmt::format("M{}", out.size() + 1)
                                            : vf.points.size() > 1 ? fmt::format("{}-{}", base, k + 1) : base;
            if (!dem.contains(q[0], q[1]))
                throw IoError(layer.file,
                              fmt::format("point '{}' (feature {}) at ({:.1f}, {:.1f}) lies outside the DEM ({})", name,
                                          vf.fid, q[0], q[1], demExtent(dem)),
                              "put the monitoring points inside the DEM, in " + key);
            for (const SitePoint& p : out)
                if (p.name == name)
                    throw IoError(layer.file, fmt::format("two monitoring points are named '{}'", name),
                                  "give each point its own name (attribute 'name'), in " + key);
            out.push_back({name, q});
        }
    }
    if (out.empty()) throw IoError(layer.file, "holds no point", fix);
    return out;
}

std::vector<ProfileLine> readProfiles(const UserSiteSpec& spec, const Raster& dem, const std::vector<Point2>& path) {
    std::vector<ProfileLine> out;
    const std::string key = spec.keyPrefix + ".profiles";
    if (spec.profiles) {
        const std::string fix = "give profile lines (LineString features, an optional 'name') in " + key;
        const VectorLayer layer = readVectorLayer(*spec.profiles, dem.crsWkt(), fix);
        for (const VectorFeature& vf : layer.features) {
            if (vf.lines.size() != 1 || vf.lines[0].size() < 2)
                throw IoError(layer.file, fmt::format("feature {} is not a line of two or more vertices", vf.fid), fix);
            for (const Point2& q : {vf.lines[0].front(), vf.lines[0].back()})
                if (!dem.contains(q[0], q[1]))
                    throw IoError(layer.file,
                                  fmt::format("feature {} ends at ({:.1f}, {:.1f}), outside the DEM ({})", vf.fid, q[0],
                                              q[1], demExtent(dem)),
                                  "draw the profile lines inside the DEM, in " + key);
            std::string name = vf.properties.contains("name") ? valueText(vf.properties["name"]) : "";
            if (name.empty()) name = fmt::format("P{}-P{}'", out.size() + 1, out.size() + 1);
            out.push_back({name, vf.lines[0].front(), vf.lines[0].back()});
        }
        if (out.empty()) throw IoError(layer.file, "holds no line", fix);
        return out;
    }
    const Polyline line(path);
    const char* names[3] = {"A-A'", "B-B'", "C-C'"};
    auto clip = [&](Point2 centre, Point2 dir, double half) {
        // Shorten the half-width until both ends lie inside the DEM.
        for (int k = 0; k < 60; ++k) {
            const Point2 a{centre[0] - half * dir[0], centre[1] - half * dir[1]};
            const Point2 b{centre[0] + half * dir[0], centre[1] + half * dir[1]};
            if (dem.contains(a[0], a[1]) && dem.contains(b[0], b[1])) return std::pair{a, b};
            half *= 0.9;
        }
        return std::pair{centre, centre};
    };
    for (int i = 0; i < 3; ++i) {
        const double s = line.length() * (i + 1) / 4.0;
        const Point2 c = line.pointAt(s), t = line.directionAt(s);
        const auto [a, b] = clip(c, {-t[1], t[0]}, 0.25 * line.length());
        if (a != b) out.push_back({names[i], a, b});
    }
    return out;
}

// The path: the user's polyline (oriented to start at the release), or the steepest descent
// from the release's centroid on the pit-filled DEM, smoothed, with the crown in front.
std::vector<Point2> makePath(const UserSiteSpec& spec, const Raster& dem, const Point2& crown, const Point2& centroid,
                             nlohmann::json& report) {
    const std::string key = spec.keyPrefix + ".path";
    if (spec.path) {
        const std::string fix = "give the path as one polyline (LineString) from the release down the valley, in " + key;
        const VectorLayer layer = readVectorLayer(*spec.path, dem.crsWkt(), fix);
        if (layer.features.size() != 1 || layer.features[0].lines.size() != 1 || layer.features[0].lines[0].size() < 2)
            throw IoError(layer.file, "must hold exactly one line of two or more vertices", fix);
        std::vector<Point2> p = layer.features[0].lines[0];
        for (std::size_t k = 0; k < p.size(); ++k)
            if (!dem.contains(p[k][0], p[k][1]))
                throw IoError(layer.file,
                              fmt::format("vertex {} ({:.1f}, {:.1f}) leaves the DEM ({})", k, p[k][0], p[k][1], demExtent(dem)),
                              "end the path inside the DEM (or give a DEM that covers it), in " + key);
        auto d2 = [&](const Point2& q) { return std::hypot(q[0] - centroid[0], q[1] - centroid[1]); };
        if (d2(p.back()) < d2(p.front())) {
            std::reverse(p.begin(), p.end());
            report["path_reversed"] = true;
        }
        report["path"] = "given";
        return p;
    }
    const Raster filled = fillDepressions(dem);
    std::vector<Point2> d8 = steepestDescentPath(filled, centroid);
    std::vector<Point2> p = smoothPath(d8, 3, 0.5 * dem.cellSize());
    if (std::hypot(p.front()[0] - crown[0], p.front()[1] - crown[1]) > 0.5 * dem.cellSize()) p.insert(p.begin(), crown);
    report["path"] = "derived";
    report["path_d8_cells"] = d8.size();
    return p;
}

}  // namespace

SiteData buildUserSite(const UserSiteSpec& spec, nlohmann::json* reportOut) {
    nlohmann::json report;
    const std::string releaseKey = spec.keyPrefix + ".release";
    const int inputs = (spec.thicknessRaster ? 1 : 0) + (spec.uniformThicknessM ? 1 : 0) + (spec.slipSurface ? 1 : 0);
    if (inputs != 1)
        throw ConfigError("", spec.keyPrefix,
                          "give exactly one of thickness (a raster), thickness_m (uniform) and slip_surface (a raster)");

    DemIngestOptions ingest = spec.ingest;
    ingest.keyPrefix = spec.keyPrefix;
    // Where the DEM has nodata at its edges (a reprojection's wedges), it is cropped to the
    // largest rectangle free of them that still holds the release and the path.
    ingest.contain.push_back(spec.release);
    if (spec.path) ingest.contain.push_back(*spec.path);
    ingest.containKey = spec.keyPrefix + (spec.path ? ".release and " + spec.keyPrefix + ".path" : ".release");
    DemIngestReport ingestReport;
    Raster dem = ingestDem(spec.dem, ingest, &ingestReport);
    if (dem.epsg() <= 0)
        throw IoError(spec.dem.string(), "its CRS has no EPSG code, which the site's files and figures need",
                      "set " + spec.keyPrefix + ".target_epsg (e.g. the UTM zone's 326xx)");
    report["dem"] = ingestReport.toJson();

    const std::vector<ReleasePart> parts = readRelease(spec, dem);
    const std::size_t n = parts.size();
    const std::string rf = spec.release.string();
    if (!spec.releaseTimesS.empty() && spec.releaseTimesS.size() != n)
        throw ConfigError("", spec.keyPrefix + ".release_times_s",
                          fmt::format("has {} values, the release has {} parts", spec.releaseTimesS.size(), n),
                          "give one release time per part, or leave it null for the release_time_s attribute");
    if (!spec.initialVelocities.empty() && spec.initialVelocities.size() != n)
        throw ConfigError("", spec.keyPrefix + ".initial_velocities_m_s",
                          fmt::format("has {} entries, the release has {} parts", spec.initialVelocities.size(), n),
                          "give one [east, north, up] per part, or leave it null for the vx/vy/vz_m_s attributes");

    // Parts onto the DEM's grid: a cell belongs to a part when its centre lies in the polygon.
    SiteData site;
    site.kind = "files";
    site.epsg = dem.epsg();
    site.parts = dem.likeThis(0.0);
    for (std::size_t k = 0; k < n; ++k) {
        const auto& ring = parts[k].rings[0];
        double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
        for (const Point2& q : ring) x0 = std::min(x0, q[0]), x1 = std::max(x1, q[0]), y0 = std::min(y0, q[1]), y1 = std::max(y1, q[1]);
        const double cs = dem.cellSize();
        const int c0 = std::max(0, static_cast<int>(std::floor((x0 - dem.originX()) / cs)));
        const int c1 = std::min(dem.cols() - 1, static_cast<int>(std::floor((x1 - dem.originX()) / cs)));
        const int r0 = std::max(0, static_cast<int>(std::floor((dem.originY() - y1) / cs)));
        const int r1 = std::min(dem.rows() - 1, static_cast<int>(std::floor((dem.originY() - y0) / cs)));
        long cells = 0;
        for (int r = r0; r <= r1; ++r)
            for (int c = c0; c <= c1; ++c) {
                if (!pointInPolygon({dem.cellCenterX(c), dem.cellCenterY(r)}, ring)) continue;
                double& cell = site.parts.at(c, r);
                if (cell > 0)
                    throw IoError(rf,
                                  fmt::format("parts '{}' and '{}' overlap (at x {:.1f}, y {:.1f})",
                                              parts[static_cast<std::size_t>(cell) - 1].value, parts[k].value,
                                              dem.cellCenterX(c), dem.cellCenterY(r)),
                                  "make the release polygons disjoint");
                cell = static_cast<double>(k + 1);
                ++cells;
            }
        if (cells == 0)
            throw IoError(rf,
                          fmt::format("part '{}' ({:.0f} m2) holds no DEM cell centre (cells are {:g} m)", parts[k].value,
                                      std::abs(polygonArea(ring)), cs),
                          "draw the part larger than a cell, or resample the DEM finer (" + spec.keyPrefix +
                              ".resolution_m)");
    }

    // Thickness, and the bed under it.
    site.dem = dem;
    site.thickness = dem.likeThis(0.0);
    long uncovered = 0, above = 0;
    double worstAbove = 0.0;
    Point2 firstUncovered{};
    if (spec.uniformThicknessM) {
        if (!(*spec.uniformThicknessM > 0.0))
            throw ConfigError("", spec.keyPrefix + ".thickness_m", "must be > 0");
        for (std::size_t i = 0; i < site.parts.data().size(); ++i)
            if (site.parts.data()[i] > 0) site.thickness.data()[i] = *spec.uniformThicknessM;
        report["thickness"] = {{"uniform_m", *spec.uniformThicknessM}};
    } else {
        const bool slip = spec.slipSurface.has_value();
        const std::filesystem::path file = slip ? *spec.slipSurface : *spec.thicknessRaster;
        const std::string key = spec.keyPrefix + (slip ? ".slip_surface" : ".thickness");
        const std::string fix = "give a raster (any CRS GDAL reads) that covers the whole release, in " + key;
        // A thickness keeps its volume (area-weighted mean); a surface is interpolated.
        const Raster onGrid = reprojectOnto(file, dem, slip ? Resampling::Bilinear : Resampling::Average, fix);
        for (int r = 0; r < dem.rows(); ++r)
            for (int c = 0; c < dem.cols(); ++c) {
                if (!(site.parts.at(c, r) > 0)) continue;
                const double v = onGrid.at(c, r);
                if (!std::isfinite(v)) {
                    if (uncovered++ == 0) firstUncovered = {dem.cellCenterX(c), dem.cellCenterY(r)};
                    continue;
                }
                double t = slip ? dem.at(c, r) - v : v;
                if (t < 0) {
                    ++above;
                    worstAbove = std::max(worstAbove, -t);
                    t = 0;
                }
                site.thickness.at(c, r) = t;
                if (slip) site.dem.at(c, r) = dem.at(c, r) - t;
            }
        if (uncovered > 0)
            throw IoError(file.string(),
                          fmt::format("does not cover the release: {} of its cells have no value (first at x {:.1f}, y "
                                      "{:.1f})",
                                      uncovered, firstUncovered[0], firstUncovered[1]),
                          fix);
        if (!slip && above > 0)
            throw IoError(file.string(), fmt::format("holds negative thickness in {} release cells (down to -{:.2f} m)", above, worstAbove),
                          "thickness is >= 0; for an erosion or slip depth give " + spec.keyPrefix + ".slip_surface");
        // A slip surface a little above the DEM at the outline is drawing noise; far above is a wrong file.
        if (slip && worstAbove > 1.0)
            throw IoError(file.string(),
                          fmt::format("lies above the DEM in {} release cells, by up to {:.1f} m", above, worstAbove),
                          "give the slip surface under a pre-event DEM (the DEM is its top), in " + key);
        report["thickness"] = {{slip ? "slip_surface" : "raster", file.string()}, {"cells_slip_above_dem", above}};
    }

    // Per part: polygon, areas, volume, release time, initial velocity.
    const double cellArea = dem.cellSize() * dem.cellSize();
    double total = 0.0, cx = 0.0, cy = 0.0, crownZ = -1e300;
    Point2 crown{};
    for (std::size_t k = 0; k < n; ++k) {
        SourcePart sp;
        sp.id = static_cast<int>(k + 1);
        const ReleasePart& rp = parts[k];
        sp.name = rp.properties.contains("name") && !valueText(rp.properties["name"]).empty() ? valueText(rp.properties["name"])
                                                                                             : rp.value;
        sp.polygon = rp.rings[0];
        if (polygonArea(sp.polygon) < 0) std::reverse(sp.polygon.begin(), sp.polygon.end());
        sp.polygonAreaM2 = polygonArea(sp.polygon);
        sp.releaseTimeS = spec.releaseTimesS.empty()
                              ? numberAttribute(rp, "release_time_s", 0.0, rf, spec.keyPrefix + ".release_times_s")
                              : spec.releaseTimesS[k];
        if (!(sp.releaseTimeS >= 0.0) || !std::isfinite(sp.releaseTimeS))
            throw IoError(rf, fmt::format("part '{}' has the release time {} s", rp.value, sp.releaseTimeS),
                          "release times are >= 0 s");
        for (int d = 0; d < 3; ++d) {
            const char* field[3] = {"vx_m_s", "vy_m_s", "vz_m_s"};
            sp.initialVelocity[d] = spec.initialVelocities.empty()
                                        ? numberAttribute(rp, field[d], 0.0, rf, spec.keyPrefix + ".initial_velocities_m_s")
                                        : spec.initialVelocities[k][d];
        }
        // Monitoring particles (their trajectories are the motion figures'): the attribute, else
        // kDefaultMonitors; source.monitors overrides them all.
        const double monitors = numberAttribute(rp, "monitors", kDefaultMonitors, rf, "source.monitors");
        if (!(monitors >= 0.0) || monitors != std::floor(monitors) || monitors > 1000)
            throw IoError(rf, fmt::format("part '{}' has the monitors attribute {}", rp.value, monitors),
                          "give a whole number of monitoring particles, 0 to 1000 (or set source.monitors)");
        sp.monitors = static_cast<int>(monitors);
        site.sourceParts.push_back(sp);
    }
    for (int r = 0; r < dem.rows(); ++r)
        for (int c = 0; c < dem.cols(); ++c) {
            const int p = static_cast<int>(site.parts.at(c, r));
            if (p <= 0) continue;
            const double t = site.thickness.at(c, r);
            total += t * cellArea;
            cx += t * dem.cellCenterX(c);
            cy += t * dem.cellCenterY(r);
            if (t > 0 && site.dem.at(c, r) > crownZ) {
                crownZ = site.dem.at(c, r);
                crown = {dem.cellCenterX(c), dem.cellCenterY(r)};
            }
        }
    measureSourceParts(site);
    for (const SourcePart& sp : site.sourceParts)
        if (!(sp.volumeM3 > 0.0))
            throw IoError(rf, fmt::format("part '{}' has no volume (its thickness is 0 in every cell)", sp.name),
                          "give the part a thickness > 0, or leave it out of the release");
    cx /= total / cellArea;
    cy /= total / cellArea;
    // The volume-weighted centroid: the start of a derived path (it lies in the release for a
    // compact release; for a crescent it may not, which the steepest descent does not mind).
    const Point2 centroid{cx, cy};
    site.crown = {crown[0], crown[1], crownZ};

    site.path = makePath(spec, site.dem, crown, centroid, report);
    site.fieldToeVertex = -1;  // no field toe known: the path's end
    site.profiles = readProfiles(spec, site.dem, site.path);
    site.points = readPoints(spec, site.dem);
    report["points"] = site.points.size();

    site.surfaceClass = dem.likeThis(static_cast<double>(SurfaceId::Other));
    for (std::size_t i = 0; i < site.parts.data().size(); ++i)
        if (site.parts.data()[i] > 0) site.surfaceClass.data()[i] = static_cast<double>(SurfaceId::SlipSurface);

    site.parameters = {{"dem", spec.dem.string()},
                       {"release", rf},
                       {"part_field", spec.partField},
                       {"thickness", spec.thicknessRaster ? nlohmann::json(spec.thicknessRaster->string()) : nlohmann::json(nullptr)},
                       {"thickness_m", spec.uniformThicknessM ? nlohmann::json(*spec.uniformThicknessM) : nlohmann::json(nullptr)},
                       {"slip_surface", spec.slipSurface ? nlohmann::json(spec.slipSurface->string()) : nlohmann::json(nullptr)},
                       {"path", spec.path ? nlohmann::json(spec.path->string()) : nlohmann::json(nullptr)},
                       {"profiles", spec.profiles ? nlohmann::json(spec.profiles->string()) : nlohmann::json(nullptr)}};
    site.constraints = measureSiteBasics(site);
    const PlaneFit fit = fitPlane(site.dem, site.parts);
    site.constraints["slip_plane_dip_deg"] = fit.dipDeg;
    site.constraints["slip_plane_dip_azimuth_deg"] = fit.dipAzimuthDeg;
    report["parts"] = nlohmann::json::array();
    for (const SourcePart& sp : site.sourceParts)
        report["parts"].push_back({{"part", sp.id}, {"name", sp.name}, {"cells", std::lround(sp.rasterAreaM2 / cellArea)},
                                   {"volume_m3", sp.volumeM3}, {"release_time_s", sp.releaseTimeS},
                                   {"monitors", sp.monitors}});
    report["volume_m3"] = total;
    if (reportOut) *reportOut = std::move(report);
    return site;
}

void writeSiteInputs(const SiteData& site, const std::filesystem::path& folder,
                     const std::map<std::string, std::string>& metadata) {
    std::vector<GeoJsonPolygon> release;
    for (const SourcePart& p : site.sourceParts)
        release.push_back({{p.polygon},
                           {{"part", p.id},
                            {"name", p.name},
                            {"release_time_s", p.releaseTimeS},
                            {"vx_m_s", p.initialVelocity[0]},
                            {"vy_m_s", p.initialVelocity[1]},
                            {"vz_m_s", p.initialVelocity[2]},
                            {"monitors", p.monitors}}});
    writeFileAtomic(folder / "release.geojson", polygonFeatureCollection(release, site.epsg, "release").dump(1));
    GeoTiffOptions tif;
    tif.metadata = metadata;
    tif.unit = "m";
    tif.bandDescription = "the surface the flow runs on (terrain.site.dem)";
    writeGeoTiff(site.dem, folder / "dem.tif", tif);
    tif.bandDescription = "release thickness (vertical, on top of dem.tif)";
    writeGeoTiff(site.thickness, folder / "release_thickness.tif", tif);
    if (!site.path.empty())
        writeFileAtomic(folder / "path.geojson", lineFeatureCollection({{site.path, {{"name", "path"}}}}, site.epsg, "path").dump(1));
    std::vector<GeoJsonLine> profiles;
    for (const ProfileLine& pr : site.profiles) profiles.push_back({{pr.from, pr.to}, {{"name", pr.name}}});
    if (!profiles.empty())
        writeFileAtomic(folder / "profiles.geojson", lineFeatureCollection(profiles, site.epsg, "profiles").dump(1));
    std::vector<GeoJsonPoint> points;
    for (const SitePoint& pt : site.points) points.push_back({pt.at, {{"name", pt.name}}});
    if (!points.empty())
        writeFileAtomic(folder / "points.geojson", pointFeatureCollection(points, site.epsg, "points").dump(1));
}

}  // namespace rockslide
