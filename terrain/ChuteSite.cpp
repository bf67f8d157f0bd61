#include "terrain/ChuteSite.hpp"

#include <cmath>

#include "pipeline/Errors.hpp"
#include "terrain/PaperFrame.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/TerrainAnalysis.hpp"
#include "terrain/TriMesh.hpp"

namespace rockslide {

nlohmann::json ChuteParams::toJson() const {
    return {{"resolution_m", resolutionM},   {"domain_m", {lengthM, widthM}},
            {"epsg", epsg},                  {"chute_deg", chuteDeg},
            {"chute_foot_x_m", chuteFootX},  {"floor_z_m", floorZ},
            {"floor_gradient", floorGradient}, {"source_top_x_m", sourceTopX},
            {"source_plan_m", {sourceLengthM, sourceWidthM}}, {"source_thickness_normal_m", sourceThicknessM}};
}

ChuteSite::ChuteSite(ChuteParams params) : m_params(std::move(params)) {}

SiteData ChuteSite::generate() const {
    const ChuteParams& p = m_params;
    if (p.resolutionM <= 0) throw ConfigError("", "terrain.site.resolution_m", "must be > 0");
    if (!(p.sourceTopX - p.sourceLengthM > p.chuteFootX && p.sourceTopX < p.lengthM && p.pathEndX < p.chuteFootX))
        throw ConfigError("", "terrain.site", "the chute source must lie on the chute and the path end on the floor");
    const int cols = static_cast<int>(std::lround(p.lengthM / p.resolutionM));
    const int rows = static_cast<int>(std::lround(p.widthM / p.resolutionM));
    const double W = cols * p.resolutionM, H = rows * p.resolutionM;
    auto anchor = transformPoints({{p.anchorLonDeg, p.anchorLatDeg}}, 4326, p.epsg).front();
    const double originX = p.resolutionM * std::round((anchor[0] - W / 2) / p.resolutionM);
    const double originY = p.resolutionM * std::round((anchor[1] - H / 2) / p.resolutionM);
    const double tanChute = std::tan(p.chuteDeg * M_PI / 180), tanWall = std::tan(p.wallSlopeDeg * M_PI / 180);
    const double yc = H / 2;
    auto bedZ = [&](double x) {
        double zFoot = p.floorZ + p.floorGradient * p.chuteFootX;
        return x <= p.chuteFootX ? p.floorZ + p.floorGradient * x : zFoot + tanChute * (x - p.chuteFootX);
    };

    SiteData site;
    site.kind = "chute";
    site.epsg = p.epsg;
    site.dem = Raster(cols, rows, originX, originY + H, p.resolutionM, 0.0);
    site.dem.setCrsWkt(wktFromEpsg(p.epsg));
    site.dem.setEpsg(p.epsg);
    site.thickness = site.dem.likeThis(0.0);
    site.parts = site.dem.likeThis(0.0);
    site.surfaceClass = site.dem.likeThis(0.0);
    const double x0 = p.sourceTopX - p.sourceLengthM, partLen = p.sourceLengthM / 3.0;
    const double tv = p.sourceThicknessM / std::cos(p.chuteDeg * M_PI / 180);
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < cols; ++c) {
            double x = (c + 0.5) * p.resolutionM, y = H - (r + 0.5) * p.resolutionM;
            double lateral = std::max(0.0, std::abs(y - yc) - p.channelHalfWidthM);
            site.dem.at(c, r) = bedZ(x) + tanWall * lateral;
            SurfaceId cls = lateral > 0 ? SurfaceId::ValleySide : (x > p.chuteFootX ? SurfaceId::SourceSlope : SurfaceId::DepositZone);
            if (x >= x0 && x <= p.sourceTopX && std::abs(y - yc) <= 0.5 * p.sourceWidthM) {
                // Part I at the front (downslope, west), III at the top.
                int part = 1 + std::min(2, static_cast<int>((x - x0) / partLen));
                site.parts.at(c, r) = part;
                site.thickness.at(c, r) = tv;
                cls = SurfaceId::SlipSurface;
            }
            site.surfaceClass.at(c, r) = static_cast<double>(cls);
        }
    auto toCrs = [&](double x, double y) { return Point2{x + originX, y + originY}; };
    site.path = {toCrs(p.sourceTopX, yc), toCrs(p.chuteFootX, yc), toCrs(p.pathEndX, yc)};
    site.crown = {site.path[0][0], site.path[0][1], site.dem.sample(site.path[0][0], site.path[0][1])};
    const char* names[3] = {"I", "II", "III"};
    for (int part = 1; part <= 3; ++part) {
        SourcePart sp;
        sp.id = part;
        sp.name = names[part - 1];
        double a = x0 + (part - 1) * partLen, b = a + partLen;
        double y0 = yc - 0.5 * p.sourceWidthM, y1 = yc + 0.5 * p.sourceWidthM;
        sp.polygon = {toCrs(a, y0), toCrs(b, y0), toCrs(b, y1), toCrs(a, y1)};
        sp.polygonAreaM2 = polygonArea(sp.polygon);
        sp.releaseTimeS = p.releaseTimesS[part - 1];
        sp.monitors = p.monitors[part - 1];
        sp.initialVelocity = paperToEastNorthUp(p.initialVelocities[part - 1], p.velocityFrameYAzimuthDeg);
        site.sourceParts.push_back(sp);
    }
    measureSourceParts(site);
    const char* pnames[6] = {"I-I'", "II-II'", "III-III'", "IV-IV'", "V-V'", "VI-VI'"};
    for (int i = 0; i < 6; ++i) {
        double x = p.chuteFootX + 250.0 - i * 80.0;  // 600 ... 200 m
        site.profiles.push_back({pnames[i], toCrs(x, yc + 0.45 * H), toCrs(x, yc - 0.45 * H)});
    }
    site.parameters = p.toJson();
    site.constraints = measureSiteBasics(site);
    PlaneFit fit = fitPlane(site.dem, site.parts);
    site.constraints["slip_plane_dip_deg"] = fit.dipDeg;
    site.constraints["slip_plane_dip_azimuth_deg"] = fit.dipAzimuthDeg;
    return site;
}

}  // namespace rockslide
