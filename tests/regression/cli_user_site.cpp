// Issue 19's "done means": a second landslide, given in GIS files the way a user gives one
// (tests/support/SecondSite.hpp: a valley in UTM zone 11N, the release of two parts in a
// GeoPackage in longitude/latitude, its thickness on a longitude/latitude grid of its own), runs
// through every stage to figures with the README's worked config (configs/your-landslide.yaml)
// as it stands, only the sizes made small.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Hdf5File.hpp"
#include "terrain/RasterIo.hpp"
#include "tests/support/Cli.hpp"
#include "tests/support/Scratch.hpp"
#include "tests/support/SecondSite.hpp"
#include "tests/support/TestPaths.hpp"

namespace fs = std::filesystem;
using nlohmann::json;
using rockslide::testing::runCli;
using rockslide::testing::SecondSite;

TEST(CliUserSite, ASecondSiteInGisFilesRunsThroughEveryStageToFigures) {
    const fs::path dir = rockslide::testing::freshScratchDir("cli_user_site");
    const SecondSite site = SecondSite::write(dir);
    // The worked config beside the data, under the names it uses.
    fs::copy_file(fs::path(ROCKSLIDE_SOURCE_DIR) / "configs" / "your-landslide.yaml", dir / "your-landslide.yaml");
    fs::create_directories(dir / "my-landslide");
    fs::copy_file(site.dem, dir / "my-landslide" / "dem.tif");
    fs::copy_file(site.release, dir / "my-landslide" / "release.gpkg");
    fs::copy_file(site.thickness, dir / "my-landslide" / "release_thickness.tif");
    fs::copy_file(site.points, dir / "my-landslide" / "points.geojson");

    const std::string small =
        " --set source.particle_count=400 --set simulate.end_time_s=6 --set simulate.snapshot_interval_s=1"
        " --set terrain.mesh.target_triangles=3000 --set render.width_px=640 --set render.height_px=480"
        " --set render.animation_width_px=320 --set 'render.snapshot_times_s=[1,3,6]'"
        " --set terrain.site.points=my-landslide/points.geojson";
    // Run from the data's folder, as the config's header says (output_dir is relative to it).
    const fs::path cwd = fs::current_path();
    fs::current_path(dir);
    const auto r = runCli("run your-landslide.yaml" + small);
    fs::current_path(cwd);
    ASSERT_EQ(r.code, 0) << r.output;
    const fs::path run = dir / "outputs" / "my-landslide";

    // The site: the user's, in its CRS, two parts with their names and release times, a derived path.
    const json sj = json::parse(rockslide::readFile(run / "terrain.site" / "site.json"));
    EXPECT_EQ(sj["kind"], "files");
    EXPECT_EQ(sj["epsg"], SecondSite::kEpsg);
    ASSERT_EQ(sj["release"]["parts"].size(), 2u);
    EXPECT_EQ(sj["release"]["parts"][0]["name"], "lower");
    EXPECT_EQ(sj["release"]["parts"][1]["release_time_s"], 1.0);
    EXPECT_TRUE(fs::exists(run / "terrain.site" / "inputs" / "path.geojson"));
    EXPECT_TRUE(fs::exists(run / "terrain.products" / "path.geojson"));

    // The source: both parts packed, in the site's frame.
    const rockslide::Hdf5File src(run / "source" / "source.h5", rockslide::Hdf5File::Mode::ReadOnly);
    const auto part = src.readInts("particles/part");
    long inPart[3] = {0, 0, 0};
    for (auto p : part) {
        ASSERT_GE(p, 1);
        ASSERT_LE(p, 2);
        ++inPart[p];
    }
    EXPECT_GT(inPart[1], 50);
    EXPECT_GT(inPart[2], 50);
    EXPECT_EQ(src.numberAttribute("/", "epsg"), SecondSite::kEpsg);

    // The flow went down the valley (east): the deposit's thickness raster is on the DEM's grid
    // and holds mass beyond the release's lower end.
    const rockslide::Raster deposit = rockslide::readRaster(run / "analyse" / "deposit_thickness.tif");
    EXPECT_EQ(deposit.epsg(), SecondSite::kEpsg);
    double beyond = 0.0;
    for (int rr = 0; rr < deposit.rows(); ++rr)
        for (int c = 0; c < deposit.cols(); ++c)
            if (deposit.cellCenterX(c) > SecondSite::kWest + 300.0 && deposit.at(c, rr) > 0) beyond += deposit.at(c, rr);
    EXPECT_GT(beyond, 0.0);

    // The monitoring points: debris moves in the release's cell from the first snapshots on; it
    // does not reach the valley point 700 m further down in 6 s. One speed column per point.
    const json metrics = json::parse(rockslide::readFile(run / "analyse" / "metrics.json"));
    ASSERT_EQ(metrics["points"].size(), 2u) << metrics.dump(1);
    const json& inRelease = metrics["points"][0];
    EXPECT_EQ(inRelease["name"], "in-release");
    ASSERT_TRUE(inRelease["arrival_s"].is_number()) << inRelease.dump();
    EXPECT_LE(inRelease["arrival_s"].get<double>(), 2.0);
    EXPECT_GT(inRelease["max_speed_m_s"].get<double>(), metrics["points_arrival_speed_m_s"].get<double>());
    EXPECT_TRUE(metrics["points"][1]["arrival_s"].is_null()) << metrics["points"][1].dump();
    const std::string series = rockslide::readFile(run / "analyse" / "point_series.csv");
    EXPECT_EQ(series.substr(0, series.find('\n')), "time_s,\"in-release speed_m_s\",\"valley speed_m_s\"");
    EXPECT_EQ(std::count(series.begin(), series.end(), '\n'), 1 + 7) << series;  // the header, snapshots 0..6 s

    // Figures, as for Wenjiagou.
    int pngs = 0;
    for (const auto& e : fs::directory_iterator(run / "render"))
        if (e.path().extension() == ".png") ++pngs;
    EXPECT_GE(pngs, 5);
}

TEST(CliUserSite, AUserDemBesideABundledSiteIsRefusedBeforeThePacking) {
    // The trap: a user's DEM (UTM 11N) given to terrain.ingest while terrain.site still
    // makes the bundled chute (UTM 48N). The mesh, the first stage reading both, refuses it.
    const fs::path dir = rockslide::testing::freshScratchDir("cli_user_site_trap");
    const SecondSite site = SecondSite::write(dir);
    std::ofstream(dir / "trap.yaml") << "run: trap\nstages: [terrain.site, terrain.ingest, terrain.mesh, source]\n"
                                        "terrain:\n  site: {kind: chute}\n  ingest: {dem: "
                                     << site.dem.string() << "}\n  mesh: {target_triangles: 1500}\n"
                                        "source: {particle_count: 150, monitors: [2, 2, 3]}\n";
    const auto r = runCli("run " + (dir / "trap.yaml").string());
    EXPECT_NE(r.code, 0) << r.output;
    EXPECT_NE(r.output.find("terrain.ingest.dem is in EPSG:32611 but terrain.site (chute) is in EPSG:32648"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("terrain.site.kind: files"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir / "outputs" / "trap" / "source" / "source.h5"));
}
