// Issue 19's new user, through the `rockslide` CLI: a geographic (EPSG:4326, 1 arc-second) DEM
// with a 6-cell hole, given as it was downloaded, with a release polygon near its west edge and
// no hand-set domain. terrain.ingest reprojects it to UTM 11N and crops it off the
// reprojection's nodata wedges, keeping the release; terrain.mesh meshes what is left.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "pipeline/AtomicFile.hpp"
#include "terrain/MeshIo.hpp"
#include "terrain/RasterIo.hpp"
#include "tests/support/Cli.hpp"
#include "tests/support/GeographicDem.hpp"
#include "tests/support/Scratch.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using rockslide::testing::GeographicDem;
using rockslide::testing::runCli;

namespace {

// The stage list of a user with a DEM and nothing else: no terrain.site, so surface ids from slope.
std::string config(const std::string& contain) {
    return "run: geo\nstages: [terrain.ingest, terrain.mesh]\nterrain:\n"
           "  ingest: {dem: dem/geo.tif, contain: [" +
           contain + "]}\n  mesh: {target_triangles: 1500, surface_ids: slope}\n";
}

}  // namespace

TEST(CliGeographicDem, IngestCropsOffTheWedgesAndMeshStaysInside) {
    const fs::path dir = rockslide::testing::freshScratchDir("cli_geographic_dem");
    fs::create_directories(dir / "dem");
    GeographicDem::write(dir / "dem" / "geo.tif");
    // The release: 1.5 to 2.5 arc seconds inside the west edge, mid-height (see terrain_DemIngest).
    const double a = GeographicDem::kArcSecond, lat = 0.5 * (GeographicDem::north() + GeographicDem::south());
    rockslide::PolygonFeature release;
    release.ring = {{GeographicDem::west() + 1.5 * a, lat - 4 * a},
                    {GeographicDem::west() + 2.5 * a, lat - 4 * a},
                    {GeographicDem::west() + 2.5 * a, lat + 4 * a},
                    {GeographicDem::west() + 1.5 * a, lat + 4 * a}};
    rockslide::writePolygonsGpkg({release}, 4326, dir / "release.gpkg", "release", {});
    std::ofstream(dir / "geo.yaml") << config("release.gpkg");  // relative to the config's folder

    const auto r = runCli("run " + (dir / "geo.yaml").string() + " --set output_dir=" + (dir / "out").string());
    ASSERT_EQ(r.code, 0) << r.output;
    const fs::path run = dir / "out" / "geo";
    const json ij = json::parse(rockslide::readFile(run / "terrain.ingest" / "ingest.json"));
    EXPECT_EQ(ij["epsg"], GeographicDem::kUtmEpsg);
    EXPECT_TRUE(ij["reprojected"].get<bool>());
    EXPECT_EQ(ij["crop"]["reason"], "edge_nodata");
    EXPECT_GT(ij["crop"]["edge_nodata_cells"].get<long>(), 1000);
    EXPECT_EQ(ij["nodata_filled_holes"], 1);
    EXPECT_EQ(ij["crop"]["contain"][0], (dir / "release.gpkg").lexically_normal().string());
    const auto extent = ij["extent"].get<std::array<double, 4>>();
    const auto release4 = ij["crop"]["contain_extent"].get<std::array<double, 4>>();
    EXPECT_GE(release4[0], extent[0]);
    EXPECT_LE(release4[2], extent[2]);
    EXPECT_GE(release4[1], extent[1]);
    EXPECT_LE(release4[3], extent[3]);

    // The DEM written has no nodata and exactly the crop's extent.
    const rockslide::Raster dem = rockslide::readRaster(run / "terrain.ingest" / "dem.tif");
    EXPECT_TRUE(std::none_of(dem.data().begin(), dem.data().end(), [](double v) { return std::isnan(v); }));
    EXPECT_NEAR(dem.minX(), extent[0], 1e-6);
    EXPECT_NEAR(dem.maxY(), extent[3], 1e-6);

    // Every mesh vertex (local frame + origin) lies in the cropped extent, and the mesh spans it.
    const rockslide::TinResult tin = rockslide::readMeshHdf5(run / "terrain.mesh" / "mesh.h5");
    ASSERT_GT(tin.mesh.triangles.size(), 100u);
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& v : tin.mesh.vertices) {
        const double x = v.x() + tin.originX, y = v.y() + tin.originY;
        x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x), y1 = std::max(y1, y);
        EXPECT_TRUE(std::isfinite(v.z()));
    }
    const double tol = 1e-6;
    EXPECT_GE(x0, extent[0] - tol);
    EXPECT_GE(y0, extent[1] - tol);
    EXPECT_LE(x1, extent[2] + tol);
    EXPECT_LE(y1, extent[3] + tol);
    EXPECT_LT(x0 - extent[0], dem.cellSize());  // the mesh reaches the crop's edges (cell centres)
    EXPECT_LT(extent[2] - x1, dem.cellSize());

    // The contain files are inputs: unchanged, nothing runs; a moved release re-runs the ingest.
    const std::string args = "run " + (dir / "geo.yaml").string() + " --set output_dir=" + (dir / "out").string();
    const auto again = runCli(args);
    EXPECT_NE(again.output.find("nothing to do"), std::string::npos) << again.output;
    for (auto& p : release.ring) p[1] += 10 * a;
    rockslide::writePolygonsGpkg({release}, 4326, dir / "release.gpkg", "release", {});
    const auto moved = runCli(args);
    ASSERT_EQ(moved.code, 0) << moved.output;
    EXPECT_NE(moved.output.find("[terrain.ingest] running"), std::string::npos) << moved.output;

    // A contain file that is not there: refused at validation, naming the key.
    std::ofstream(dir / "missing.yaml") << config("nowhere.gpkg");
    const auto missing = runCli("run " + (dir / "missing.yaml").string() + " --set output_dir=" + (dir / "out3").string());
    EXPECT_NE(missing.code, 0);
    EXPECT_NE(missing.output.find("terrain.ingest.contain"), std::string::npos) << missing.output;
    EXPECT_NE(missing.output.find("does not exist"), std::string::npos) << missing.output;

    // A release in the north-west wedge of the reprojected grid: one clear error, before the mesh.
    const auto corner = rockslide::transformPoints(
        {{ij["crop"]["uncropped_extent"][0].get<double>() + 30.0, ij["crop"]["uncropped_extent"][3].get<double>() - 30.0}},
        GeographicDem::kUtmEpsg, 4326)[0];
    std::ofstream(dir / "wedge.geojson") << "{\"type\": \"FeatureCollection\", \"features\": [{\"type\": \"Feature\", "
                                            "\"properties\": {}, \"geometry\": {\"type\": \"Point\", \"coordinates\": ["
                                         << fmt::format("{:.9f}, {:.9f}", corner[0], corner[1]) << "]}}]}";
    std::ofstream(dir / "wedge.yaml") << config("wedge.geojson");
    const auto bad = runCli("run " + (dir / "wedge.yaml").string() + " --set output_dir=" + (dir / "out2").string());
    EXPECT_NE(bad.code, 0);
    for (const char* s : {"terrain.ingest.contain", "geo.tif", "wedge.geojson", "the largest rectangle free of edge nodata is"})
        EXPECT_NE(bad.output.find(s), std::string::npos) << s << "\n" << bad.output;
    EXPECT_FALSE(fs::exists(dir / "out2" / "geo" / "terrain.mesh" / "mesh.h5"));
    fs::remove_all(dir);
}
