#include "terrain/VectorFile.hpp"

#include <gdal_priv.h>
#include <ogr_spatialref.h>
#include <ogrsf_frmts.h>

#include <algorithm>
#include <memory>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "terrain/GdalSupport.hpp"

namespace rockslide {

namespace {

std::vector<Point2> ringPoints(const OGRSimpleCurve& curve) {
    std::vector<Point2> r;
    r.reserve(curve.getNumPoints());
    for (int i = 0; i < curve.getNumPoints(); ++i) r.push_back({curve.getX(i), curve.getY(i)});
    return r;
}

void addPolygon(VectorFeature& f, const OGRPolygon& p) {
    std::vector<std::vector<Point2>> rings;
    for (const OGRLinearRing* ring : p) {
        std::vector<Point2> r = ringPoints(*ring);
        if (r.size() > 1 && r.front() == r.back()) r.pop_back();
        rings.push_back(std::move(r));
    }
    if (!rings.empty()) f.polygons.push_back(std::move(rings));
}

nlohmann::json fieldValue(const OGRFeature& feature, int i) {
    if (!feature.IsFieldSetAndNotNull(i)) return nullptr;
    switch (feature.GetFieldDefnRef(i)->GetType()) {
        case OFTInteger:
        case OFTInteger64:
            return static_cast<long long>(feature.GetFieldAsInteger64(i));
        case OFTReal:
            return feature.GetFieldAsDouble(i);
        default:
            return std::string(feature.GetFieldAsString(i));
    }
}

}  // namespace

bool VectorLayer::hasField(const std::string& name) const {
    return std::find(fields.begin(), fields.end(), name) != fields.end();
}

VectorLayer readVectorLayer(const std::filesystem::path& file, const std::string& targetWkt, const std::string& fix,
                            const std::string& layerName) {
    gdal::ensureInitialised();
    const std::string f = file.string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec)) throw IoError(f, "file not found", fix);
    OGRSpatialReference target;
    if (targetWkt.empty() || target.importFromWkt(targetWkt.c_str()) != OGRERR_NONE)
        throw IoError(f, "the grid it should be brought onto has no readable CRS", "re-run terrain.ingest");
    target.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    gdal::takeLastError();
    gdal::DatasetPtr ds(
        static_cast<GDALDataset*>(GDALOpenEx(f.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, nullptr, nullptr, nullptr)));
    if (!ds) throw IoError(f, "not a vector file GDAL can read: " + gdal::takeLastError(), fix);
    if (ds->GetLayerCount() < 1) throw IoError(f, "holds no vector layer", fix);
    OGRLayer* layer = layerName.empty() ? ds->GetLayer(0) : ds->GetLayerByName(layerName.c_str());
    if (!layer) {
        std::string names;
        for (int i = 0; i < ds->GetLayerCount(); ++i) names += (i ? ", " : "") + std::string(ds->GetLayer(i)->GetName());
        throw IoError(f, fmt::format("has no layer '{}' (its layers: {})", layerName, names), fix);
    }
    const OGRSpatialReference* srs = layer->GetSpatialRef();
    if (!srs || srs->IsEmpty())
        throw IoError(f, "has no coordinate reference system",
                      "assign the one it was made in (ogr2ogr -a_srs EPSG:<code> out.gpkg " + f + ")");
    OGRSpatialReference source(*srs);
    source.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
    std::unique_ptr<OGRCoordinateTransformation> ct(OGRCreateCoordinateTransformation(&source, &target));
    if (!ct) throw IoError(f, "its CRS cannot be transformed to the DEM's: " + gdal::takeLastError(), fix);

    VectorLayer out;
    out.file = f;
    out.layer = layer->GetName();
    const OGRFeatureDefn* defn = layer->GetLayerDefn();
    for (int i = 0; i < defn->GetFieldCount(); ++i) out.fields.push_back(defn->GetFieldDefn(i)->GetNameRef());
    layer->ResetReading();
    for (auto& feature : *layer) {
        const OGRGeometry* g = feature->GetGeometryRef();
        if (!g || g->IsEmpty()) continue;
        std::unique_ptr<OGRGeometry> copy(g->clone());
        if (copy->transform(ct.get()) != OGRERR_NONE)
            throw IoError(f, fmt::format("feature {} cannot be transformed to the DEM's CRS: {}", feature->GetFID(),
                                         gdal::takeLastError()),
                          fix);
        VectorFeature vf;
        vf.fid = feature->GetFID();
        switch (wkbFlatten(copy->getGeometryType())) {
            case wkbPolygon:
                addPolygon(vf, *copy->toPolygon());
                break;
            case wkbMultiPolygon:
                for (const OGRPolygon* p : *copy->toMultiPolygon()) addPolygon(vf, *p);
                break;
            case wkbLineString:
                vf.lines.push_back(ringPoints(*copy->toLineString()));
                break;
            case wkbMultiLineString:
                for (const OGRLineString* l : *copy->toMultiLineString()) vf.lines.push_back(ringPoints(*l));
                break;
            case wkbPoint:
                vf.points.push_back({copy->toPoint()->getX(), copy->toPoint()->getY()});
                break;
            case wkbMultiPoint:
                for (const OGRPoint* p : *copy->toMultiPoint()) vf.points.push_back({p->getX(), p->getY()});
                break;
            default:
                throw IoError(f, fmt::format("feature {} is a {}, not a polygon, line or point", feature->GetFID(),
                                             copy->getGeometryName()),
                              fix);
        }
        OGREnvelope env;
        copy->getEnvelope(&env);
        vf.minX = env.MinX, vf.minY = env.MinY, vf.maxX = env.MaxX, vf.maxY = env.MaxY;
        for (int i = 0; i < defn->GetFieldCount(); ++i) vf.properties[out.fields[i]] = fieldValue(*feature, i);
        out.features.push_back(std::move(vf));
    }
    return out;
}

}  // namespace rockslide
