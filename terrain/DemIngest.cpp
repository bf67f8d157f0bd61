#include "terrain/DemIngest.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "terrain/GdalSupport.hpp"
#include "terrain/VectorExtent.hpp"

namespace rockslide {
namespace {

using gdal::DatasetPtr;

std::string wktOf(const OGRSpatialReference& srs) {
    char* wkt = nullptr;
    srs.exportToWkt(&wkt);
    std::string s = wkt ? wkt : "";
    CPLFree(wkt);
    return s;
}

int epsgOf(const OGRSpatialReference& srs) {
    OGRSpatialReference copy(srs);
    const char* auth = copy.GetAuthorityName(nullptr);
    const char* code = copy.GetAuthorityCode(nullptr);
    if (!(auth && code) && copy.AutoIdentifyEPSG() == OGRERR_NONE) {
        auth = copy.GetAuthorityName(nullptr);
        code = copy.GetAuthorityCode(nullptr);
    }
    if (auth && code && std::string(auth) == "EPSG") return std::atoi(code);
    return 0;
}

// Fills every 4-connected nodata region of at most maxCells cells by inverse-distance
// weighting from the valid cells around it; throws on a larger one.
void fillHoles(Raster& r, int maxCells, const std::string& file, const std::string& key, long& filled, int& holes) {
    const int nc = r.cols(), nr = r.rows();
    std::vector<int> label(static_cast<std::size_t>(nc) * nr, -1);
    std::vector<int> stack, cells;
    int next = 0;
    for (int row = 0; row < nr; ++row) {
        for (int col = 0; col < nc; ++col) {
            std::size_t idx = static_cast<std::size_t>(row) * nc + col;
            if (!std::isnan(r.data()[idx]) || label[idx] >= 0) continue;
            cells.clear();
            stack.assign(1, static_cast<int>(idx));
            label[idx] = next;
            while (!stack.empty()) {
                int k = stack.back();
                stack.pop_back();
                cells.push_back(k);
                int c = k % nc, rr = k / nc;
                const int dc[4] = {1, -1, 0, 0}, dr[4] = {0, 0, 1, -1};
                for (int d = 0; d < 4; ++d) {
                    int c2 = c + dc[d], r2 = rr + dr[d];
                    if (c2 < 0 || r2 < 0 || c2 >= nc || r2 >= nr) continue;
                    std::size_t k2 = static_cast<std::size_t>(r2) * nc + c2;
                    if (label[k2] < 0 && std::isnan(r.data()[k2])) {
                        label[k2] = next;
                        stack.push_back(static_cast<int>(k2));
                    }
                }
            }
            if (static_cast<int>(cells.size()) > maxCells) {
                int c = cells.front() % nc, rr = cells.front() / nc;
                throw IoError(file,
                              fmt::format("a nodata region of {} cells (from x = {:.1f}, y = {:.1f}) is larger than "
                                          "{}.max_hole_cells = {}",
                                          cells.size(), r.cellCenterX(c), r.cellCenterY(rr), key, maxCells),
                              "crop it away with " + key + ".domain, fill it in a GIS, or raise " + key + ".max_hole_cells");
            }
            // Boundary: valid cells 8-adjacent to the region.
            std::vector<std::array<double, 3>> boundary;
            for (int k : cells) {
                int c = k % nc, rr = k / nc;
                for (int dr = -1; dr <= 1; ++dr)
                    for (int dc = -1; dc <= 1; ++dc) {
                        int c2 = c + dc, r2 = rr + dr;
                        if (c2 < 0 || r2 < 0 || c2 >= nc || r2 >= nr) continue;
                        double z = r.at(c2, r2);
                        if (!std::isnan(z)) boundary.push_back({double(c2), double(r2), z});
                    }
            }
            if (boundary.empty()) continue;  // only if the whole raster is nodata; checked earlier
            for (int k : cells) {
                double c = k % nc, rr = k / nc, sw = 0, sz = 0;
                for (const auto& b : boundary) {
                    double d2 = (b[0] - c) * (b[0] - c) + (b[1] - rr) * (b[1] - rr);
                    double w = 1.0 / d2;
                    sw += w;
                    sz += w * b[2];
                }
                filled++;
                r.data()[k] = sz / sw;
            }
            holes++;
            next++;
        }
    }
}

std::string boxText(const std::array<double, 4>& b) {
    return fmt::format("[{:.1f}, {:.1f}, {:.1f}, {:.1f}]", b[0], b[1], b[2], b[3]);
}

std::array<double, 4> windowBox(const Raster& r, const CellWindow& w) {
    return {r.originX() + w.col0 * r.cellSize(), r.originY() - w.row1 * r.cellSize(), r.originX() + w.col1 * r.cellSize(),
            r.originY() - w.row0 * r.cellSize()};
}

// The cells a box touches (a point or a line still touches one cell across).
CellWindow cellsOf(const Raster& r, const std::array<double, 4>& b) {
    CellWindow w;
    w.col0 = static_cast<int>(std::floor((b[0] - r.originX()) / r.cellSize() + 1e-9));
    w.col1 = static_cast<int>(std::ceil((b[2] - r.originX()) / r.cellSize() - 1e-9));
    w.row0 = static_cast<int>(std::floor((r.originY() - b[3]) / r.cellSize() + 1e-9));
    w.row1 = static_cast<int>(std::ceil((r.originY() - b[1]) / r.cellSize() - 1e-9));
    w.col0 = std::max(w.col0, 0);
    w.row0 = std::max(w.row0, 0);
    w.col1 = std::min(std::max(w.col1, w.col0 + 1), r.cols());
    w.row1 = std::min(std::max(w.row1, w.row0 + 1), r.rows());
    return w;
}

Raster cropTo(const Raster& dem, const CellWindow& w) {
    Raster cropped(w.cols(), w.rows(), dem.originX() + w.col0 * dem.cellSize(), dem.originY() - w.row0 * dem.cellSize(),
                   dem.cellSize());
    for (int r = w.row0; r < w.row1; ++r)
        for (int c = w.col0; c < w.col1; ++c) cropped.at(c - w.col0, r - w.row0) = dem.at(c, r);
    cropped.setCrsWkt(dem.crsWkt());
    cropped.setEpsg(dem.epsg());
    return cropped;
}

}  // namespace

std::vector<char> edgeNodataMask(const Raster& r) {
    const int nc = r.cols(), nr = r.rows();
    std::vector<char> edge(static_cast<std::size_t>(nc) * nr, 0);
    std::vector<std::size_t> stack;
    auto seed = [&](int c, int row) {
        const std::size_t k = static_cast<std::size_t>(row) * nc + c;
        if (!edge[k] && std::isnan(r.data()[k])) {
            edge[k] = 1;
            stack.push_back(k);
        }
    };
    for (int c = 0; c < nc; ++c) seed(c, 0), seed(c, nr - 1);
    for (int row = 0; row < nr; ++row) seed(0, row), seed(nc - 1, row);
    while (!stack.empty()) {
        const std::size_t k = stack.back();
        stack.pop_back();
        const int c = static_cast<int>(k % nc), row = static_cast<int>(k / nc);
        if (c > 0) seed(c - 1, row);
        if (c + 1 < nc) seed(c + 1, row);
        if (row > 0) seed(c, row - 1);
        if (row + 1 < nr) seed(c, row + 1);
    }
    return edge;
}

std::optional<CellWindow> largestFreeWindow(const std::vector<char>& free, int cols, int rows,
                                            const std::optional<CellWindow>& required) {
    if (cols < 0 || rows < 0 || free.size() != static_cast<std::size_t>(cols) * rows)
        throw std::invalid_argument("largestFreeWindow: the mask is not cols x rows");
    std::vector<int> height(static_cast<std::size_t>(cols), 0), stack;
    stack.reserve(static_cast<std::size_t>(cols));
    std::optional<CellWindow> best;
    for (int row = 0; row < rows; ++row) {
        for (int c = 0; c < cols; ++c) height[c] = free[static_cast<std::size_t>(row) * cols + c] ? height[c] + 1 : 0;
        // The stack holds columns of strictly increasing height; a column popped by a lower (or
        // equal) one is the lowest bar of the rectangle from the column under it to c - 1, as
        // high as that bar, with its bottom on this row.
        stack.clear();
        for (int c = 0; c <= cols; ++c) {
            const int h = c < cols ? height[c] : 0;
            while (!stack.empty() && height[stack.back()] >= h) {
                const int top = height[stack.back()];
                stack.pop_back();
                if (top == 0) continue;
                const CellWindow w{stack.empty() ? 0 : stack.back() + 1, row - top + 1, c, row + 1};
                if (required && !w.contains(*required)) continue;
                if (!best || w.cells() > best->cells()) best = w;
            }
            if (c < cols) stack.push_back(c);
        }
    }
    return best;
}

int utmEpsgFor(double lonDeg, double latDeg) {
    int zone = static_cast<int>(std::floor((lonDeg + 180.0) / 6.0)) + 1;
    zone = std::clamp(zone, 1, 60);
    return (latDeg >= 0 ? 32600 : 32700) + zone;
}

nlohmann::json DemIngestReport::toJson() const {
    return {{"file", file},
            {"driver", driver},
            {"source_crs", sourceCrs},
            {"crs", crs},
            {"epsg", epsg},
            {"reprojected", reprojected},
            {"cropped", cropped},
            {"cols", cols},
            {"rows", rows},
            {"resolution_m", cellSize},
            {"extent", {extent[0], extent[1], extent[2], extent[3]}},
            {"nodata_filled_cells", filledCells},
            {"nodata_filled_holes", filledHoles},
            {"crop",
             {{"reason", cropReason},
              {"uncropped_extent", {uncroppedExtent[0], uncroppedExtent[1], uncroppedExtent[2], uncroppedExtent[3]}},
              {"edge_nodata_cells", edgeNodataCells},
              {"data_cells_cropped", dataCellsCropped},
              {"contain", containFiles},
              {"contain_extent", containExtent ? nlohmann::json{(*containExtent)[0], (*containExtent)[1],
                                                                (*containExtent)[2], (*containExtent)[3]}
                                               : nlohmann::json()}}},
            {"min_elevation_m", minElevation},
            {"max_elevation_m", maxElevation}};
}

Raster ingestDem(const std::filesystem::path& file, const DemIngestOptions& opt, DemIngestReport* report) {
    gdal::ensureInitialised();
    const std::string f = file.string();
    const std::string& key = opt.keyPrefix;
    std::error_code ec;
    if (!std::filesystem::exists(file, ec))
        throw IoError(f, "DEM file not found", "check " + key + ".dem (relative paths start at the config file's folder)");
    if (std::filesystem::is_directory(file, ec))
        throw IoError(f, "is a folder, not a DEM file", "point " + key + ".dem at a raster file");
    if (std::filesystem::file_size(file, ec) == 0)
        throw IoError(f, "DEM file is empty", "re-download or re-export the DEM");

    gdal::takeLastError();
    GDALDriverH identified = GDALIdentifyDriver(f.c_str(), nullptr);
    DatasetPtr ds(static_cast<GDALDataset*>(GDALOpenEx(f.c_str(), GDAL_OF_RASTER | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
    if (!ds) {
        std::string why = gdal::takeLastError();
        if (!identified)
            throw IoError(f, "not a raster format GDAL recognises" + (why.empty() ? "" : ": " + why),
                          "give a GeoTIFF, COG, Arc/Info ASCII grid or another GDAL raster");
        // A file that GDAL opens as vector data (GeoJSON, Shapefile, a GPKG of features) is
        // sound, just not a DEM.
        DatasetPtr vector(static_cast<GDALDataset*>(
            GDALOpenEx(f.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
        gdal::takeLastError();
        if (vector)
            throw IoError(f,
                          std::string("not a raster: GDAL reads it as vector data (") +
                              (vector->GetDriver() ? vector->GetDriver()->GetDescription() : "unknown driver") + ")",
                          "point " + key + ".dem at an elevation raster (GeoTIFF, COG, ASCII grid, ...)");
        throw IoError(f, "truncated or corrupt raster: " + why, "re-download or re-export the DEM");
    }
    if (ds->GetRasterCount() < 1)
        throw IoError(f, "holds no raster band", "give an elevation raster, not a vector file");
    std::string driverName = ds->GetDriver() ? ds->GetDriver()->GetDescription() : "";

    // Read everything once: detects truncated files whose header is intact.
    const int nc0 = ds->GetRasterXSize(), nr0 = ds->GetRasterYSize();
    GDALRasterBand* band = ds->GetRasterBand(1);
    std::vector<double> values(static_cast<std::size_t>(nc0) * nr0);
    if (band->RasterIO(GF_Read, 0, 0, nc0, nr0, values.data(), nc0, nr0, GDT_Float64, 0, 0, nullptr) != CE_None)
        throw IoError(f, "truncated or corrupt raster (reading the cells failed: " + gdal::takeLastError() + ")",
                      "re-download or re-export the DEM");
    int hasNodata = 0;
    double nodata = band->GetNoDataValue(&hasNodata);
    bool nodataIsNan = hasNodata && std::isnan(nodata);
    long nValid = 0, nNan = 0;
    for (double v : values) {
        if (std::isnan(v)) {
            nNan++;
        } else if (!(hasNodata && v == nodata)) {
            nValid++;
        }
    }
    if (nNan > 0 && !nodataIsNan)
        throw IoError(f, fmt::format("holds {} NaN elevations that are not declared nodata", nNan),
                      "declare NaN as nodata (gdal_edit.py -a_nodata nan) or replace the NaNs");
    if (nValid == 0)
        throw IoError(f, "holds only nodata cells, no elevation at all", "check the file is the DEM you meant");

    // CRS.
    OGRSpatialReference srs;
    bool assigned = false;
    if (const OGRSpatialReference* s = ds->GetSpatialRef(); s && !s->IsEmpty()) {
        srs = *s;
    } else if (opt.sourceEpsg > 0) {
        if (srs.importFromEPSG(opt.sourceEpsg) != OGRERR_NONE)
            throw ConfigError(f, key + ".source_epsg", "unknown EPSG code " + std::to_string(opt.sourceEpsg));
        assigned = true;
    } else {
        throw IoError(f, "has no coordinate reference system",
                      "assign one (gdal_edit.py -a_srs EPSG:32648 FILE, or a .prj next to an ASCII grid) or set " + key +
                          ".source_epsg");
    }
    srs.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    double gt[6];
    if (ds->GetGeoTransform(gt) != CE_None)
        throw IoError(f, "has no georeferencing (geotransform)", "georeference the DEM in a GIS first");

    int sourceEpsg = epsgOf(srs);
    bool metric = srs.IsProjected() && std::abs(srs.GetLinearUnits() - 1.0) < 1e-9;
    int targetEpsg = opt.targetEpsg;
    if (targetEpsg == 0 && !metric) {
        // Centre of the raster in geographic coordinates -> its UTM zone.
        OGRSpatialReference geo;
        geo.SetWellKnownGeogCS("WGS84");
        geo.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
        std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&srs, &geo));
        double cx = gt[0] + gt[1] * nc0 / 2.0 + gt[2] * nr0 / 2.0;
        double cy = gt[3] + gt[4] * nc0 / 2.0 + gt[5] * nr0 / 2.0;
        if (!ct || !ct->Transform(1, &cx, &cy))
            throw IoError(f, "cannot locate the DEM on the globe to pick a UTM zone", "set " + key + ".target_epsg");
        targetEpsg = utmEpsgFor(cx, cy);
    }
    bool northUpSquare = gt[2] == 0.0 && gt[4] == 0.0 && gt[5] < 0.0 &&
                         std::abs(gt[1] + gt[5]) <= 1e-9 * std::abs(gt[1]);
    bool needWarp = !metric || !northUpSquare || (targetEpsg != 0 && targetEpsg != sourceEpsg) ||
                    (opt.resolutionM > 0 && std::abs(opt.resolutionM - gt[1]) > 1e-9);

    Raster dem;
    DemIngestReport rep;
    rep.file = f;
    rep.driver = driverName;
    rep.sourceCrs = srs.GetName() ? srs.GetName() : "";
    if (needWarp) {
        OGRSpatialReference dst;
        if (targetEpsg == 0) {
            dst = srs;
        } else if (dst.importFromEPSG(targetEpsg) != OGRERR_NONE) {
            throw ConfigError(f, key + ".target_epsg", "unknown EPSG code " + std::to_string(targetEpsg));
        }
        if (!dst.IsProjected() || std::abs(dst.GetLinearUnits() - 1.0) > 1e-9)
            throw ConfigError(f, key + ".target_epsg", "EPSG:" + std::to_string(targetEpsg) + " is not a projected CRS in metres",
                              "use a UTM zone, e.g. 32648");
        std::vector<std::string> args = {"-of", "MEM", "-ot", "Float64", "-r", "bilinear", "-dstnodata", "nan",
                                         "-t_srs", wktOf(dst)};
        if (assigned) {
            args.push_back("-s_srs");
            args.push_back(wktOf(srs));
        }
        if (hasNodata && !nodataIsNan) {
            args.push_back("-srcnodata");
            args.push_back(fmt::format("{}", nodata));
        }
        if (opt.resolutionM > 0) {
            args.push_back("-tr");
            args.push_back(fmt::format("{}", opt.resolutionM));
            args.push_back(fmt::format("{}", opt.resolutionM));
        }
        gdal::DatasetPtr warped = gdal::warp(ds.get(), std::move(args));
        if (!warped) throw IoError(f, "reprojection failed: " + gdal::takeLastError(), "reproject the DEM in a GIS first");
        double wgt[6];
        warped->GetGeoTransform(wgt);
        int nc = warped->GetRasterXSize(), nr = warped->GetRasterYSize();
        // GDAL's suggested output has square cells; make sure.
        if (std::abs(wgt[1] + wgt[5]) > 1e-6 * wgt[1])
            throw IoError(f, "reprojection gave non-square cells", "set " + key + ".resolution_m");
        dem = Raster(nc, nr, wgt[0], wgt[3], wgt[1]);
        if (warped->GetRasterBand(1)->RasterIO(GF_Read, 0, 0, nc, nr, dem.data().data(), nc, nr, GDT_Float64, 0, 0, nullptr) != CE_None)
            throw IoError(f, "reading the reprojected DEM failed: " + gdal::takeLastError(), "reproject the DEM in a GIS first");
        dem.setCrsWkt(wktOf(dst));
        dem.setEpsg(epsgOf(dst));
        rep.reprojected = true;
    } else {
        dem = Raster(nc0, nr0, gt[0], gt[3], gt[1]);
        dem.data() = std::move(values);
        if (hasNodata && !nodataIsNan)
            for (double& v : dem.data())
                if (v == nodata) v = std::numeric_limits<double>::quiet_NaN();
        dem.setCrsWkt(wktOf(srs));
        dem.setEpsg(sourceEpsg);
    }

    if (dem.cellSize() > opt.maxResolutionM * (1.0 + 1e-9))
        throw ConfigError(f, key + ".max_resolution_m",
                          fmt::format("the DEM's cells are {:.4g} m, coarser than the allowed {:.4g} m", dem.cellSize(),
                                      opt.maxResolutionM),
                          "use a finer DEM or raise " + key + ".max_resolution_m");

    // Nodata connected to the border (the reprojection's wedges, a ragged margin) is cropped away;
    // the rest are holes, filled or refused below.
    std::vector<char> edge;
    if (std::any_of(dem.data().begin(), dem.data().end(), [](double v) { return std::isnan(v); })) {
        edge = edgeNodataMask(dem);
        rep.edgeNodataCells = static_cast<long>(std::count(edge.begin(), edge.end(), char(1)));
    }
    rep.uncroppedExtent = {dem.minX(), dem.minY(), dem.maxX(), dem.maxY()};
    const std::string epsgText = dem.epsg() > 0 ? fmt::format("EPSG:{}", dem.epsg()) : std::string("the output CRS");

    // What the crop must keep: the contain files' features, in the output CRS.
    const std::string containKey = opt.containKey.empty() ? key + ".contain" : opt.containKey;
    std::optional<CellWindow> required;
    std::string containNames;
    std::vector<std::pair<std::string, std::array<double, 4>>> containBoxes;  // each file's features
    if (!opt.contain.empty()) {
        std::array<double, 4> box{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                                  -std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
        const double tol = 1e-6 * dem.cellSize();
        for (const auto& c : opt.contain) {
            const VectorExtent e = readVectorExtent(c, dem.crsWkt(), containKey);
            const auto& b = e.box;
            // Each file on its own, so that the error names the one that misses the DEM.
            if (b[0] < dem.minX() - tol || b[2] > dem.maxX() + tol || b[1] < dem.minY() - tol || b[3] > dem.maxY() + tol) {
                const bool disjoint = b[2] <= dem.minX() || b[0] >= dem.maxX() || b[3] <= dem.minY() || b[1] >= dem.maxY();
                throw ConfigError(f, containKey,
                                  fmt::format("the features of {} lie in {} ({}), {} the DEM's extent {}", c.string(),
                                              boxText(b), epsgText, disjoint ? "outside" : "partly outside",
                                              boxText(rep.uncroppedExtent)),
                                  "give a DEM that covers them, or check the files' CRS");
            }
            box = {std::min(box[0], b[0]), std::min(box[1], b[1]), std::max(box[2], b[2]), std::max(box[3], b[3])};
            rep.containFiles.push_back(c.string());
            containBoxes.emplace_back(c.string(), b);
            containNames += (containNames.empty() ? "" : ", ") + c.string();
        }
        rep.containExtent = box;
        required = cellsOf(dem, box);
    }
    std::vector<char> free;
    if (!edge.empty()) {
        free.resize(edge.size());
        for (std::size_t k = 0; k < edge.size(); ++k) free[k] = !edge[k];
    }
    // The largest valid extent, constrained by the features if that has a solution, for messages.
    auto validExtentText = [&]() {
        if (free.empty()) return boxText(rep.uncroppedExtent) + " (" + epsgText + ")";
        std::optional<CellWindow> w = largestFreeWindow(free, dem.cols(), dem.rows(), required);
        if (!w) w = largestFreeWindow(free, dem.cols(), dem.rows());
        return w ? boxText(windowBox(dem, *w)) + " (" + epsgText + ")" : std::string("none");
    };

    std::optional<CellWindow> window;
    if (opt.domain) {
        const auto& d = *opt.domain;
        if (!(d[0] < d[2] && d[1] < d[3]))
            throw ConfigError(f, key + ".domain", "domain must be [xmin, ymin, xmax, ymax] with xmin < xmax and ymin < ymax");
        const double tol = 1e-6 * dem.cellSize();
        if (d[0] < dem.minX() - tol || d[2] > dem.maxX() + tol || d[1] < dem.minY() - tol || d[3] > dem.maxY() + tol)
            throw ConfigError(f, key + ".domain",
                              fmt::format("domain [{:.1f}, {:.1f}, {:.1f}, {:.1f}] is not inside the DEM's extent "
                                          "[{:.1f}, {:.1f}, {:.1f}, {:.1f}] (EPSG:{})",
                                          d[0], d[1], d[2], d[3], dem.minX(), dem.minY(), dem.maxX(), dem.maxY(), dem.epsg()),
                              "give a domain inside the extent, in the target CRS, or null for the whole DEM");
        int c0 = static_cast<int>(std::floor((d[0] - dem.originX()) / dem.cellSize() + 1e-9));
        int c1 = static_cast<int>(std::ceil((d[2] - dem.originX()) / dem.cellSize() - 1e-9));
        int r0 = static_cast<int>(std::floor((dem.originY() - d[3]) / dem.cellSize() + 1e-9));
        int r1 = static_cast<int>(std::ceil((dem.originY() - d[1]) / dem.cellSize() - 1e-9));
        c0 = std::max(c0, 0);
        r0 = std::max(r0, 0);
        c1 = std::min(c1, dem.cols());
        r1 = std::min(r1, dem.rows());
        if (c1 - c0 < 2 || r1 - r0 < 2)
            throw ConfigError(f, key + ".domain", "domain covers fewer than 2 x 2 cells", "enlarge the domain");
        window = CellWindow{c0, r0, c1, r1};
        if (required && !window->contains(*required))
            throw ConfigError(f, key + ".domain",
                              fmt::format("domain {} does not contain the features of {} ({} {})",
                                          boxText(windowBox(dem, *window)), containNames, containKey,
                                          boxText(*rep.containExtent)),
                              "enlarge the domain to contain them, or null to crop automatically");
        long inside = 0;
        if (!edge.empty())
            for (int r = r0; r < r1; ++r)
                for (int c = c0; c < c1; ++c) inside += edge[static_cast<std::size_t>(r) * dem.cols() + c];
        if (inside > 0)
            throw ConfigError(f, key + ".domain",
                              fmt::format("domain {} holds {} cells of edge nodata (nodata connected to the DEM's "
                                          "border: a reprojection's wedges or the DEM's own margin)",
                                          boxText(windowBox(dem, *window)), inside),
                              "give a domain inside " + validExtentText() +
                                  ", the largest rectangle free of edge nodata, or null to crop to it automatically");
        rep.cropReason = "domain";
    } else if (rep.edgeNodataCells > 0) {
        window = largestFreeWindow(free, dem.cols(), dem.rows(), required);
        if (!window && required) {
            // Which files are the trouble: those that no valid rectangle holds even on their own.
            std::string alone;
            for (const auto& [name, b] : containBoxes)
                if (!largestFreeWindow(free, dem.cols(), dem.rows(), cellsOf(dem, b)))
                    alone += fmt::format("{}{} (its features in {})", alone.empty() ? "" : ", ", name, boxText(b));
            const std::string culprit = alone.empty() ? "each file fits on its own, not all of them together"
                                                      : "on its own, no such rectangle holds " + alone;
            throw ConfigError(f, containKey,
                              fmt::format("no rectangle free of edge nodata (nodata connected to the DEM's border: a "
                                          "reprojection's wedges or the DEM's own margin) contains the features of {}, "
                                          "which lie in {} ({}); {}; the largest rectangle free of edge nodata is {}",
                                          containNames, boxText(*rep.containExtent), epsgText, culprit,
                                          validExtentText()),
                              "give a DEM whose data reaches farther past the features, or set " + key +
                                  ".domain to an extent inside the valid one and drop " + containKey);
        }
        if (!window || window->cols() < 2 || window->rows() < 2)
            throw IoError(f, "no rectangle of 2 x 2 cells is free of nodata connected to the DEM's border",
                          "check the file is the DEM you meant, or fill its nodata in a GIS");
        rep.cropReason = "edge_nodata";
    }
    if (window) {
        long kept = 0;
        for (int r = window->row0; r < window->row1; ++r)
            for (int c = window->col0; c < window->col1; ++c) kept += !std::isnan(dem.at(c, r));
        rep.dataCellsCropped = std::count_if(dem.data().begin(), dem.data().end(), [](double v) { return !std::isnan(v); }) - kept;
        dem = cropTo(dem, *window);
        rep.cropped = true;
    }
    if (std::none_of(dem.data().begin(), dem.data().end(), [](double v) { return !std::isnan(v); }))
        throw IoError(f, "holds only nodata inside the domain", "move " + key + ".domain onto the DEM's data");

    fillHoles(dem, opt.maxHoleCells, f, key, rep.filledCells, rep.filledHoles);

    rep.epsg = dem.epsg();
    {
        OGRSpatialReference out;
        out.importFromWkt(dem.crsWkt().c_str());
        rep.crs = out.GetName() ? out.GetName() : "";
    }
    rep.cols = dem.cols();
    rep.rows = dem.rows();
    rep.cellSize = dem.cellSize();
    rep.extent = {dem.minX(), dem.minY(), dem.maxX(), dem.maxY()};
    auto [mn, mx] = std::minmax_element(dem.data().begin(), dem.data().end());
    rep.minElevation = *mn;
    rep.maxElevation = *mx;
    if (report) *report = rep;
    return dem;
}

}  // namespace rockslide
