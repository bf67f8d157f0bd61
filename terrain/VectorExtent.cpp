#include "terrain/VectorExtent.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "terrain/GdalSupport.hpp"

namespace rockslide {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

void grow(std::array<double, 4>& box, double x0, double y0, double x1, double y1) {
    box[0] = std::min(box[0], x0);
    box[1] = std::min(box[1], y0);
    box[2] = std::max(box[2], x1);
    box[3] = std::max(box[3], y1);
}

// Band 1's valid cells: their footprint in the dataset's CRS, then transformed.
void rasterExtent(GDALDataset& ds, OGRCoordinateTransformation& ct, const std::string& f, const std::string& fix,
                  VectorExtent& out) {
    double gt[6];
    if (ds.GetGeoTransform(gt) != CE_None) throw IoError(f, "has no georeferencing (geotransform)", fix);
    const int nc = ds.GetRasterXSize(), nr = ds.GetRasterYSize();
    GDALRasterBand* band = ds.GetRasterBand(1);
    int hasNodata = 0;
    const double nodata = band->GetNoDataValue(&hasNodata);
    // Row by row: a release thickness raster can be large.
    std::vector<double> line(static_cast<std::size_t>(nc));
    int c0 = nc, c1 = -1, r0 = nr, r1 = -1;
    for (int r = 0; r < nr; ++r) {
        if (band->RasterIO(GF_Read, 0, r, nc, 1, line.data(), nc, 1, GDT_Float64, 0, 0, nullptr) != CE_None)
            throw IoError(f, "reading the raster failed: " + gdal::takeLastError(), fix);
        for (int c = 0; c < nc; ++c) {
            const double z = line[static_cast<std::size_t>(c)];
            if (std::isnan(z) || (hasNodata && z == nodata)) continue;
            c0 = std::min(c0, c), c1 = std::max(c1, c), r0 = std::min(r0, r), r1 = std::max(r1, r);
            out.features++;
        }
    }
    if (out.features == 0) throw IoError(f, "holds no valid cell (all nodata)", fix);
    // The valid cells' corners in the file's CRS (a rotated geotransform: the box of its corners).
    std::array<double, 4> src{kInf, kInf, -kInf, -kInf};
    for (int col : {c0, c1 + 1})
        for (int row : {r0, r1 + 1}) {
            const double x = gt[0] + gt[1] * col + gt[2] * row, y = gt[3] + gt[4] * col + gt[5] * row;
            grow(src, x, y, x, y);
        }
    double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    if (!ct.TransformBounds(src[0], src[1], src[2], src[3], &x0, &y0, &x1, &y1, 21))
        throw IoError(f, "its extent cannot be transformed to the DEM's CRS: " + gdal::takeLastError(), fix);
    out.box = {x0, y0, x1, y1};
}

void layerExtent(OGRLayer& layer, const OGRSpatialReference* datasetSrs, const OGRSpatialReference& target,
                 const std::string& f, const std::string& fix, VectorExtent& out) {
    const OGRSpatialReference* srs = layer.GetSpatialRef();
    if (!srs || srs->IsEmpty()) srs = datasetSrs;
    if (!srs || srs->IsEmpty())
        throw IoError(f, fmt::format("layer '{}' has no coordinate reference system", layer.GetName()),
                      "assign one (ogr2ogr -a_srs EPSG:XXXX, or a .prj next to a Shapefile); " + fix);
    OGRSpatialReference source(*srs);
    source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&source, &target));
    if (!ct) throw IoError(f, "its CRS cannot be transformed to the DEM's CRS: " + gdal::takeLastError(), fix);
    layer.ResetReading();
    for (auto& feature : layer) {
        const OGRGeometry* g = feature->GetGeometryRef();
        if (!g || g->IsEmpty()) continue;
        std::unique_ptr<OGRGeometry> copy(g->clone());
        if (copy->transform(ct.get()) != OGRERR_NONE)
            throw IoError(f, fmt::format("feature {} cannot be transformed to the DEM's CRS", feature->GetFID()), fix);
        OGREnvelope env;
        copy->getEnvelope(&env);
        grow(out.box, env.MinX, env.MinY, env.MaxX, env.MaxY);
        out.features++;
    }
}

}  // namespace

VectorExtent readVectorExtent(const std::filesystem::path& file, const std::string& targetWkt, const std::string& key) {
    gdal::ensureInitialised();
    const std::string f = file.string();
    const std::string fix = "check " + key + " (vector features in any OGR format, or a raster, with a CRS)";
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) throw IoError(f, "not found", fix);
    OGRSpatialReference target;
    if (targetWkt.empty() || target.importFromWkt(targetWkt.c_str()) != OGRERR_NONE)
        throw IoError(f, "the DEM's CRS is unknown, so the file cannot be placed on it", "give the DEM a CRS");
    target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    gdal::takeLastError();
    gdal::DatasetPtr ds(static_cast<GDALDataset*>(
        GDALOpenEx(f.c_str(), GDAL_OF_RASTER | GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
    if (!ds) throw IoError(f, "not a vector or raster file GDAL can read: " + gdal::takeLastError(), fix);
    VectorExtent out;
    out.box = {kInf, kInf, -kInf, -kInf};
    if (ds->GetRasterCount() >= 1) {
        out.raster = true;
        const OGRSpatialReference* srs = ds->GetSpatialRef();
        if (!srs || srs->IsEmpty())
            throw IoError(f, "has no coordinate reference system", "assign one (gdal_edit.py -a_srs EPSG:XXXX); " + fix);
        OGRSpatialReference source(*srs);
        source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
        std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&source, &target));
        if (!ct) throw IoError(f, "its CRS cannot be transformed to the DEM's CRS: " + gdal::takeLastError(), fix);
        rasterExtent(*ds, *ct, f, fix, out);
        return out;
    }
    for (int i = 0; i < ds->GetLayerCount(); ++i) layerExtent(*ds->GetLayer(i), ds->GetSpatialRef(), target, f, fix, out);
    if (out.features == 0) throw IoError(f, "holds no geometry", fix);
    return out;
}

}  // namespace rockslide
