// A user's landslide from GIS files (terrain/UserSite.hpp): the bundled chute written in the
// files' form reads back to the same rasters; a second site in other CRSs (tests/support/
// SecondSite.hpp) reads with the volume its thickness raster holds, its parts and attributes,
// and a derived path down its valley; every bad geometric input is one error naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "tests/support/Scratch.hpp"
#include "tests/support/SecondSite.hpp"
#include "terrain/ChuteSite.hpp"
#include "terrain/UserSite.hpp"

using namespace rockslide;
using rockslide::testing::SecondSite;

namespace {

std::string errorOf(const UserSiteSpec& spec) {
    try {
        buildUserSite(spec);
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

void writeText(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

// A GeoJSON polygon in EPSG:32611 (the "crs" member names it).
std::string polygonUtm11(const std::vector<std::array<double, 2>>& ring) {
    std::string c;
    for (const auto& q : ring) c += (c.empty() ? "" : ",") + ("[" + std::to_string(q[0]) + "," + std::to_string(q[1]) + "]");
    c += ",[" + std::to_string(ring[0][0]) + "," + std::to_string(ring[0][1]) + "]";
    return R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32611"}},)"
           R"("features":[{"type":"Feature","properties":{"part":1},"geometry":{"type":"Polygon","coordinates":[[)" +
           c + "]]}}]}";
}

class TerrainUserSite : public ::testing::Test {
protected:
    void SetUp() override {
        dir = rockslide::testing::freshScratchDir("user_site");
        site = SecondSite::write(dir);
        spec.dem = site.dem;
        spec.release = site.release;
        spec.thicknessRaster = site.thickness;
    }
    std::filesystem::path dir;
    SecondSite site;
    UserSiteSpec spec;
};

}  // namespace

TEST_F(TerrainUserSite, TheChuteInItsFilesFormReadsBackToTheSameRasters) {
    const SiteData chute = ChuteSite(ChuteParams{}).generate();
    writeSite(chute, dir / "chute", {});
    writeSiteInputs(chute, dir / "chute", {});
    UserSiteSpec s;
    s.dem = dir / "chute" / "dem.tif";
    s.release = dir / "chute" / "release.geojson";
    s.thicknessRaster = dir / "chute" / "release_thickness.tif";
    s.path = dir / "chute" / "path.geojson";
    s.profiles = dir / "chute" / "profiles.geojson";
    const SiteData back = buildUserSite(s);
    ASSERT_EQ(back.dem.cols(), chute.dem.cols());
    ASSERT_EQ(back.dem.rows(), chute.dem.rows());
    EXPECT_EQ(back.dem.originX(), chute.dem.originX());
    EXPECT_EQ(back.dem.originY(), chute.dem.originY());
    for (std::size_t i = 0; i < chute.parts.data().size(); ++i) {
        ASSERT_EQ(back.parts.data()[i], chute.parts.data()[i]) << "cell " << i;
        // The files are Float32: the same thickness to its precision.
        ASSERT_EQ(back.thickness.data()[i], static_cast<double>(static_cast<float>(chute.thickness.data()[i])));
    }
    ASSERT_EQ(back.sourceParts.size(), 3u);
    for (int p = 0; p < 3; ++p) {
        EXPECT_EQ(back.sourceParts[p].name, chute.sourceParts[p].name);
        EXPECT_EQ(back.sourceParts[p].releaseTimeS, chute.sourceParts[p].releaseTimeS);
        EXPECT_NEAR(back.sourceParts[p].volumeM3, chute.sourceParts[p].volumeM3, 1e-5 * chute.sourceParts[p].volumeM3);
    }
    ASSERT_EQ(back.path.size(), chute.path.size());
    for (std::size_t k = 0; k < chute.path.size(); ++k) EXPECT_EQ(back.path[k], chute.path[k]);
    ASSERT_EQ(back.profiles.size(), chute.profiles.size());
    EXPECT_EQ(back.profiles[2].name, chute.profiles[2].name);
    EXPECT_EQ(back.profiles[2].from, chute.profiles[2].from);
}

TEST_F(TerrainUserSite, ASecondSiteInOtherCrsReadsWithItsPartsVolumeAndAttributes) {
    nlohmann::json report;
    const SiteData s = buildUserSite(spec, &report);
    EXPECT_EQ(s.epsg, SecondSite::kEpsg);
    ASSERT_EQ(s.sourceParts.size(), 2u);
    EXPECT_EQ(s.sourceParts[0].name, "lower");
    EXPECT_EQ(s.sourceParts[1].name, "upper");
    EXPECT_EQ(s.sourceParts[0].releaseTimeS, 0.0);
    EXPECT_EQ(s.sourceParts[1].releaseTimeS, 1.0);
    // The GeoPackage's longitude/latitude polygons come back on the UTM grid: each part's area
    // as rasterised within a cell's worth of perimeter of the polygon's.
    for (int p = 0; p < 2; ++p) {
        const double polygon = std::abs(polygonArea(SecondSite::partRingUtm(p + 1)));
        EXPECT_NEAR(s.sourceParts[p].polygonAreaM2, polygon, 1e-3 * polygon);
        EXPECT_NEAR(s.sourceParts[p].rasterAreaM2, polygon, 0.15 * polygon);
    }
    // The thickness, averaged from its own longitude/latitude grid, is the linear field at the
    // cell centres (the mean of a linear field over a cell is its centre value): the volume
    // within 1 %, each cell within 0.2 m.
    double expected = 0.0, got = 0.0;
    for (int r = 0; r < s.parts.rows(); ++r)
        for (int c = 0; c < s.parts.cols(); ++c) {
            if (!(s.parts.at(c, r) > 0)) continue;
            const double t = SecondSite::thicknessAt(s.parts.cellCenterX(c), s.parts.cellCenterY(r));
            EXPECT_NEAR(s.thickness.at(c, r), t, 0.2);
            expected += t * 100.0;
            got += s.thickness.at(c, r) * 100.0;
        }
    EXPECT_NEAR(got, expected, 0.01 * expected);
    EXPECT_NEAR(report["volume_m3"].get<double>(), got, 1e-6 * got);
    // The bed is the DEM (thickness on top of it).
    EXPECT_EQ(s.dem.at(30, 30), static_cast<double>(static_cast<float>(SecondSite::elevation(305.0, 395.0))));
}

TEST_F(TerrainUserSite, TheDerivedPathRunsDownTheValleyToTheEdge) {
    nlohmann::json report;
    const SiteData s = buildUserSite(spec, &report);
    EXPECT_EQ(report["path"], "derived");
    ASSERT_GE(s.path.size(), 3u);
    // From the crown, down the valley: elevations fall along it, it ends on the eastern edge,
    // and below the release it keeps to the valley's 60 m wide floor.
    const Polyline line(s.path);
    double zPrev = 1e300;
    for (double d = 0; d <= line.length(); d += 20.0) {
        const auto q = line.pointAt(d);
        const double z = s.dem.sample(q[0], q[1]);
        EXPECT_LT(z, zPrev + 1.0) << "at " << d << " m";
        zPrev = std::min(zPrev, z);
        const double u = q[0] - SecondSite::kWest, v = q[1] - SecondSite::kSouth;
        if (u > 300) EXPECT_LT(std::abs(v - SecondSite::centreV(u)), 30.0 + SecondSite::kCell) << "at u = " << u;
    }
    EXPECT_GT(s.path.back()[0], SecondSite::kWest + 1400.0 - 2 * SecondSite::kCell);
    EXPECT_EQ(s.profiles.size(), 3u);
    // The crown is the release's highest cell, at its upper (western) end.
    EXPECT_LT(s.crown[0] - SecondSite::kWest, 80.0);
}

TEST_F(TerrainUserSite, UniformThicknessAndReleaseTimesFromTheConfig) {
    spec.thicknessRaster.reset();
    spec.uniformThicknessM = 10.0;
    spec.releaseTimesS = {2.0, 3.0};
    spec.initialVelocities = {{1.0, 0.0, 0.0}, {0.0, 2.0, -0.5}};
    const SiteData s = buildUserSite(spec);
    EXPECT_EQ(s.sourceParts[0].releaseTimeS, 2.0);
    EXPECT_EQ(s.sourceParts[1].initialVelocity[1], 2.0);
    EXPECT_NEAR(s.sourceParts[0].volumeM3, 10.0 * s.sourceParts[0].rasterAreaM2, 1e-9);
    spec.releaseTimesS = {2.0};
    EXPECT_NE(errorOf(spec).find("release_times_s"), std::string::npos) << errorOf(spec);
}

TEST_F(TerrainUserSite, ASlipSurfaceLowersTheBedByTheThickness) {
    // The DEM as pre-event surface and a slip plane 10 m under it: the release holds 10 m and
    // the bed the flow runs on is the slip surface inside the release, the DEM outside.
    Raster slip(SecondSite::kCols, SecondSite::kRows, SecondSite::kWest,
                SecondSite::kSouth + SecondSite::kRows * SecondSite::kCell, SecondSite::kCell);
    slip.setEpsg(SecondSite::kEpsg);
    slip.setCrsWkt(wktFromEpsg(SecondSite::kEpsg));
    for (int r = 0; r < slip.rows(); ++r)
        for (int c = 0; c < slip.cols(); ++c)
            slip.at(c, r) = SecondSite::elevation(slip.cellCenterX(c) - SecondSite::kWest, slip.cellCenterY(r) - SecondSite::kSouth) - 10.0;
    writeGeoTiff(slip, dir / "slip.tif");
    spec.thicknessRaster.reset();
    spec.slipSurface = dir / "slip.tif";
    const SiteData s = buildUserSite(spec);
    const UserSiteSpec plain = [&] {
        UserSiteSpec p = spec;
        p.slipSurface.reset();
        p.uniformThicknessM = 1.0;
        return p;
    }();
    const SiteData top = buildUserSite(plain);
    int in = 0;
    for (std::size_t i = 0; i < s.parts.data().size(); ++i) {
        if (s.parts.data()[i] > 0) {
            ++in;
            EXPECT_NEAR(s.thickness.data()[i], 10.0, 1e-3);
            EXPECT_NEAR(s.dem.data()[i], top.dem.data()[i] - 10.0, 1e-3);
        } else {
            EXPECT_EQ(s.dem.data()[i], top.dem.data()[i]);
        }
    }
    EXPECT_GT(in, 50);
}

TEST_F(TerrainUserSite, EveryBadGeometryIsOneErrorNamingTheFile) {
    // Outside the DEM, partly outside, zero area.
    const double W = SecondSite::kWest, S = SecondSite::kSouth;
    writeText(dir / "far.geojson", polygonUtm11({{W + 5000, S}, {W + 5100, S}, {W + 5100, S + 100}, {W + 5000, S + 100}}));
    writeText(dir / "edge.geojson", polygonUtm11({{W - 50, S + 300}, {W + 100, S + 300}, {W + 100, S + 400}, {W - 50, S + 400}}));
    writeText(dir / "flat.geojson", polygonUtm11({{W + 100, S + 300}, {W + 200, S + 300}, {W + 300, S + 300}}));
    UserSiteSpec s = spec;
    s.release = dir / "far.geojson";
    std::string e = errorOf(s);
    EXPECT_NE(e.find("far.geojson"), std::string::npos) << e;
    EXPECT_NE(e.find("outside the DEM"), std::string::npos) << e;
    EXPECT_EQ(e.find("partly"), std::string::npos) << e;
    EXPECT_NE(e.find("terrain.site.release"), std::string::npos) << e;
    s.release = dir / "edge.geojson";
    e = errorOf(s);
    EXPECT_NE(e.find("partly outside the DEM"), std::string::npos) << e;
    EXPECT_NE(e.find("terrain.site.release"), std::string::npos) << e;
    s.release = dir / "flat.geojson";
    EXPECT_NE(errorOf(s).find("zero area"), std::string::npos) << errorOf(s);

    // A thickness raster that does not cover the release.
    Raster small(3, 3, W + 150, S + 420, 10.0, 5.0);
    small.setEpsg(SecondSite::kEpsg);
    small.setCrsWkt(wktFromEpsg(SecondSite::kEpsg));
    writeGeoTiff(small, dir / "small.tif");
    s = spec;
    s.thicknessRaster = dir / "small.tif";
    e = errorOf(s);
    EXPECT_NE(e.find("small.tif"), std::string::npos) << e;
    EXPECT_NE(e.find("does not cover the release"), std::string::npos) << e;

    // A thickness raster with no CRS.
    Raster bare = small;
    bare.setEpsg(0);
    bare.setCrsWkt("");
    writeGeoTiff(bare, dir / "bare.tif");
    s.thicknessRaster = dir / "bare.tif";
    e = errorOf(s);
    EXPECT_NE(e.find("bare.tif"), std::string::npos) << e;
    EXPECT_NE(e.find("no coordinate reference system"), std::string::npos) << e;

    // A path that leaves the DEM.
    writeText(dir / "path.geojson",
              R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32611"}},)"
              R"("features":[{"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[)" +
                  std::to_string(W + 100) + "," + std::to_string(S + 370) + "],[" + std::to_string(W + 2000) + "," +
                  std::to_string(S + 370) + "]]}}]}");
    s = spec;
    s.path = dir / "path.geojson";
    e = errorOf(s);
    EXPECT_NE(e.find("path.geojson"), std::string::npos) << e;
    EXPECT_NE(e.find("partly outside the DEM"), std::string::npos) << e;
    EXPECT_NE(e.find("terrain.site.path"), std::string::npos) << e;
    EXPECT_EQ(e.find("release.gpkg"), std::string::npos) << e;

    // Two thickness inputs at once.
    s = spec;
    s.uniformThicknessM = 3.0;
    EXPECT_NE(errorOf(s).find("exactly one of"), std::string::npos);
}

TEST_F(TerrainUserSite, MonitoringPointsAreReadInTheDemsCrsAndCheckedAgainstIt) {
    // The points file is in longitude/latitude; they come back in UTM 11N where they were put.
    spec.points = site.points;
    const SiteData s = buildUserSite(spec);
    ASSERT_EQ(s.points.size(), 2u);
    for (int k = 0; k < 2; ++k) {
        EXPECT_EQ(s.points[k].name, SecondSite::kPointNames[k]);
        EXPECT_NEAR(s.points[k].at[0], SecondSite::pointUtm(k)[0], 1e-3);
        EXPECT_NEAR(s.points[k].at[1], SecondSite::pointUtm(k)[1], 1e-3);
    }
    // Written back as GIS files and into site.json, they read back the same.
    writeSite(s, dir / "out", {});
    writeSiteInputs(s, dir / "out" / "inputs", {});
    const auto back = sitePointsFromJson(nlohmann::json::parse(readFile(dir / "out" / "site.json")), "site.json");
    ASSERT_EQ(back.size(), 2u);
    EXPECT_EQ(back[1].name, "valley");
    EXPECT_EQ(back[1].at, s.points[1].at);
    UserSiteSpec again = spec;
    again.points = dir / "out" / "inputs" / "points.geojson";
    EXPECT_EQ(buildUserSite(again).points[0].at, s.points[0].at);

    // Outside the DEM, two of one name, a line given as points: one error each naming the file.
    const double W = SecondSite::kWest, S = SecondSite::kSouth;
    const auto pointsFile = [&](const std::string& name, const std::string& features) {
        writeText(dir / name,
                  R"({"type":"FeatureCollection","crs":{"type":"name","properties":{"name":"urn:ogc:def:crs:EPSG::32611"}},)"
                  R"("features":[)" + features + "]}");
        UserSiteSpec bad = spec;
        bad.points = dir / name;
        return errorOf(bad);
    };
    const auto point = [](const std::string& name, double x, double y) {
        return R"({"type":"Feature","properties":{"name":")" + name + R"("},"geometry":{"type":"Point","coordinates":[)" +
               std::to_string(x) + "," + std::to_string(y) + "]}}";
    };
    std::string e = pointsFile("far_points.geojson", point("gauge", W + 2000, S + 300));
    EXPECT_NE(e.find("far_points.geojson"), std::string::npos) << e;
    EXPECT_NE(e.find("point 'gauge'"), std::string::npos) << e;
    EXPECT_NE(e.find("outside the DEM"), std::string::npos) << e;
    EXPECT_NE(e.find("terrain.site.points"), std::string::npos) << e;
    e = pointsFile("twice.geojson", point("gauge", W + 500, S + 300) + "," + point("gauge", W + 600, S + 300));
    EXPECT_NE(e.find("two monitoring points are named 'gauge'"), std::string::npos) << e;
    e = pointsFile("line.geojson",
                   R"({"type":"Feature","properties":{},"geometry":{"type":"LineString","coordinates":[[)" +
                       std::to_string(W + 500) + "," + std::to_string(S + 300) + "],[" + std::to_string(W + 600) + "," +
                       std::to_string(S + 300) + "]]}}");
    EXPECT_NE(e.find("is not a point"), std::string::npos) << e;
}
