#include "terrain/GeoJson.hpp"

namespace rockslide {

namespace {

nlohmann::json emptyCollection(int epsg, const std::string& name) {
    nlohmann::json fc = {{"type", "FeatureCollection"}, {"features", nlohmann::json::array()}};
    if (!name.empty()) fc["name"] = name;
    if (epsg > 0)
        fc["crs"] = {{"type", "name"},
                     {"properties", {{"name", "urn:ogc:def:crs:EPSG::" + std::to_string(epsg)}}}};
    return fc;
}

}  // namespace

nlohmann::json lineFeatureCollection(const std::vector<GeoJsonLine>& features, int epsg, const std::string& name) {
    nlohmann::json fc = emptyCollection(epsg, name);
    for (const GeoJsonLine& f : features) {
        nlohmann::json positions = nlohmann::json::array();
        for (const Point2& p : f.points) positions.push_back({p[0], p[1]});
        fc["features"].push_back({{"type", "Feature"},
                                  {"properties", f.properties.is_null() ? nlohmann::json::object() : f.properties},
                                  {"geometry", {{"type", "LineString"}, {"coordinates", positions}}}});
    }
    return fc;
}

nlohmann::json pointFeatureCollection(const std::vector<GeoJsonPoint>& features, int epsg, const std::string& name) {
    nlohmann::json fc = emptyCollection(epsg, name);
    for (const GeoJsonPoint& f : features)
        fc["features"].push_back({{"type", "Feature"},
                                  {"properties", f.properties.is_null() ? nlohmann::json::object() : f.properties},
                                  {"geometry", {{"type", "Point"}, {"coordinates", {f.point[0], f.point[1]}}}}});
    return fc;
}

nlohmann::json polygonFeatureCollection(const std::vector<GeoJsonPolygon>& features, int epsg,
                                        const std::string& name) {
    nlohmann::json fc = emptyCollection(epsg, name);
    for (const GeoJsonPolygon& f : features) {
        nlohmann::json coordinates = nlohmann::json::array();
        for (const auto& ring : f.rings) {
            nlohmann::json positions = nlohmann::json::array();
            for (const Point2& p : ring) positions.push_back({p[0], p[1]});
            if (!ring.empty() && ring.back() != ring.front())
                positions.push_back({ring.front()[0], ring.front()[1]});
            coordinates.push_back(std::move(positions));
        }
        fc["features"].push_back({{"type", "Feature"},
                                  {"properties", f.properties.is_null() ? nlohmann::json::object() : f.properties},
                                  {"geometry", {{"type", "Polygon"}, {"coordinates", coordinates}}}});
    }
    return fc;
}

}  // namespace rockslide
