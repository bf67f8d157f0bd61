// DEM ingest: every kind of bad input gives one clear error naming the file and the fix; good
// inputs are reprojected, cropped and hole-filled as asked. The files are built in the test.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "terrain/DemIngest.hpp"
#include "terrain/RasterIo.hpp"

using namespace rockslide;
namespace fs = std::filesystem;

namespace {

class TerrainDemIngest : public ::testing::Test {
protected:
    void SetUp() override {
        m_dir = fs::temp_directory_path() / fmt::format("rockslide_ingest_{}_{}", ::getpid(), m_counter++);
        fs::create_directories(m_dir);
    }
    void TearDown() override { fs::remove_all(m_dir); }

    // A 40 x 30 plane at 30 m in EPSG:32648: z = 1000 + 0.1 x_local - 0.05 y_local.
    Raster plane(double cell = 30.0) const {
        Raster r(40, 30, 416000.0, 3491000.0, cell);
        r.setEpsg(32648);
        for (int row = 0; row < r.rows(); ++row)
            for (int c = 0; c < r.cols(); ++c)
                r.at(c, row) = 1000 + 0.1 * (r.cellCenterX(c) - r.minX()) - 0.05 * (r.cellCenterY(row) - r.minY());
        return r;
    }
    fs::path write(const Raster& r, const std::string& name) const {
        fs::path p = m_dir / name;
        writeGeoTiff(r, p);
        return p;
    }
    fs::path writeText(const std::string& name, const std::string& text) const {
        fs::path p = m_dir / name;
        std::ofstream(p) << text;
        return p;
    }
    // Expects exception E whose message names the file and carries a fix in parentheses.
    template <typename E>
    std::string expectError(const fs::path& file, const DemIngestOptions& opt, const std::string& fragment) {
        try {
            ingestDem(file, opt);
        } catch (const E& e) {
            std::string what = e.what();
            EXPECT_NE(what.find(file.string()), std::string::npos) << what;
            EXPECT_NE(what.find(fragment), std::string::npos) << what;
            EXPECT_NE(what.find("("), std::string::npos) << "no fix given: " << what;
            return what;
        } catch (const std::exception& e) {
            ADD_FAILURE() << "wrong exception type: " << e.what();
            return "";
        }
        ADD_FAILURE() << "no exception for " << file;
        return "";
    }

    fs::path m_dir;
    static inline int m_counter = 0;
};

}  // namespace

TEST_F(TerrainDemIngest, ReadsAProjectedGeoTiffAsIs) {
    Raster src = plane();
    DemIngestReport rep;
    Raster dem = ingestDem(write(src, "dem.tif"), {}, &rep);
    EXPECT_EQ(dem.cols(), 40);
    EXPECT_EQ(dem.rows(), 30);
    EXPECT_EQ(dem.epsg(), 32648);
    EXPECT_DOUBLE_EQ(dem.cellSize(), 30.0);
    EXPECT_NEAR(dem.at(7, 9), src.at(7, 9), 1e-3);  // Float32 storage
    EXPECT_FALSE(rep.reprojected);
    EXPECT_EQ(rep.driver, "GTiff");
    EXPECT_DOUBLE_EQ(rep.extent[0], 416000.0);
    EXPECT_DOUBLE_EQ(rep.extent[3], 3491000.0);
}

TEST_F(TerrainDemIngest, ReprojectsGeographicToTheUtmZone) {
    // 0.0003 deg cells around the Wenjiagou site, in WGS 84 longitude/latitude.
    Raster geo(60, 50, 104.10, 31.56, 0.0003);
    geo.setEpsg(4326);
    for (int r = 0; r < geo.rows(); ++r)
        for (int c = 0; c < geo.cols(); ++c) geo.at(c, r) = 1500 + 10 * c - 5 * r;
    DemIngestReport rep;
    Raster dem = ingestDem(write(geo, "geo.tif"), {}, &rep);
    EXPECT_TRUE(rep.reprojected);
    EXPECT_EQ(dem.epsg(), 32648);  // 104.1 E, 31.6 N: UTM zone 48 N
    EXPECT_GT(dem.cellSize(), 20.0);
    EXPECT_LT(dem.cellSize(), 40.0);
    // A point's elevation survives the reprojection (bilinear, linear field: nearly exact).
    auto utm = transformPoints({{104.10 + 30.5 * 0.0003, 31.56 - 20.5 * 0.0003}}, 4326, 32648).front();
    EXPECT_NEAR(dem.sample(utm[0], utm[1]), 1500 + 10 * 30 - 5 * 20, 2.0);
    EXPECT_EQ(utmEpsgFor(104.1, 31.5), 32648);
    EXPECT_EQ(utmEpsgFor(-70.0, -33.0), 32719);
    // Reprojection to a named CRS.
    DemIngestOptions opt;
    opt.targetEpsg = 32647;
    opt.maxHoleCells = 1000;  // the rotated footprint leaves nodata wedges along the edges
    EXPECT_EQ(ingestDem(m_dir / "geo.tif", opt).epsg(), 32647);
}

TEST_F(TerrainDemIngest, CropsToTheDomain) {
    DemIngestOptions opt;
    opt.domain = std::array<double, 4>{416300.0, 3490400.0, 416900.0, 3490800.0};
    DemIngestReport rep;
    Raster dem = ingestDem(write(plane(), "dem.tif"), opt, &rep);
    EXPECT_EQ(dem.cols(), 20);
    EXPECT_EQ(dem.rows(), 14);  // 400 m / 30 m, rounded outward to whole cells
    EXPECT_LE(dem.minX(), 416300.0);
    EXPECT_GE(dem.maxX(), 416900.0);
    EXPECT_TRUE(rep.cropped);
}

TEST_F(TerrainDemIngest, FillsSmallHolesByInterpolation) {
    Raster src = plane();
    Raster holed = src;
    for (int r = 10; r < 12; ++r)
        for (int c = 20; c < 23; ++c) holed.at(c, r) = std::nan("");
    DemIngestReport rep;
    DemIngestOptions opt;
    opt.maxHoleCells = 6;
    Raster dem = ingestDem(write(holed, "holes.tif"), opt, &rep);
    EXPECT_EQ(rep.filledCells, 6);
    EXPECT_EQ(rep.filledHoles, 1);
    for (int r = 10; r < 12; ++r)
        for (int c = 20; c < 23; ++c) {
            EXPECT_FALSE(std::isnan(dem.at(c, r)));
            EXPECT_NEAR(dem.at(c, r), src.at(c, r), 1.0);  // the plane, up to IDW smoothing
        }
}

TEST_F(TerrainDemIngest, RefusesLargeHoles) {
    Raster holed = plane();
    for (int r = 5; r < 15; ++r)
        for (int c = 5; c < 15; ++c) holed.at(c, r) = std::nan("");
    DemIngestOptions opt;
    opt.maxHoleCells = 25;
    expectError<IoError>(write(holed, "bighole.tif"), opt, "100 cells");
}

TEST_F(TerrainDemIngest, MissingFile) {
    expectError<IoError>(m_dir / "nope.tif", {}, "not found");
}

TEST_F(TerrainDemIngest, NotARaster) {
    expectError<IoError>(writeText("notes.tif", "this is not a raster, just text\n"), {}, "not a raster");
}

TEST_F(TerrainDemIngest, TruncatedFile) {
    fs::path p = write(plane(), "cut.tif");
    auto size = fs::file_size(p);
    fs::resize_file(p, size / 2);
    expectError<IoError>(p, {}, "corrupt");
}

TEST_F(TerrainDemIngest, NoCrs) {
    // An Arc/Info ASCII grid without a .prj has no CRS.
    std::string grid = "ncols 4\nnrows 3\nxllcorner 416000\nyllcorner 3490000\ncellsize 30\nNODATA_value -9999\n"
                       "1 2 3 4\n5 6 7 8\n9 10 11 12\n";
    fs::path p = writeText("dem.asc", grid);
    std::string what = expectError<IoError>(p, {}, "no coordinate reference system");
    EXPECT_NE(what.find("source_epsg"), std::string::npos);
    // With the CRS supplied, the same grid reads.
    DemIngestOptions opt;
    opt.sourceEpsg = 32648;
    Raster dem = ingestDem(p, opt);
    EXPECT_EQ(dem.cols(), 4);
    EXPECT_DOUBLE_EQ(dem.at(3, 0), 4.0);
    EXPECT_DOUBLE_EQ(dem.at(0, 2), 9.0);
}

TEST_F(TerrainDemIngest, AllNodata) {
    Raster r = plane();
    for (double& v : r.data()) v = std::nan("");
    expectError<IoError>(write(r, "empty.tif"), {}, "only nodata");
}

TEST_F(TerrainDemIngest, NanElevations) {
    // NaN in a grid whose nodata value is -9999: NaN is not declared missing.
    std::string grid = "ncols 3\nnrows 2\nxllcorner 0\nyllcorner 0\ncellsize 30\nNODATA_value -9999\n1.5 nan 3.5\n4.5 5.5 6.5\n";
    DemIngestOptions opt;
    opt.sourceEpsg = 32648;
    expectError<IoError>(writeText("nan.asc", grid), opt, "NaN elevations");
}

TEST_F(TerrainDemIngest, DomainOutsideTheRaster) {
    DemIngestOptions opt;
    opt.domain = std::array<double, 4>{500000.0, 3490000.0, 501000.0, 3491000.0};
    expectError<ConfigError>(write(plane(), "dem.tif"), opt, "not inside the DEM's extent");
}

TEST_F(TerrainDemIngest, ResolutionCoarserThanAllowed) {
    DemIngestOptions opt;
    opt.maxResolutionM = 10.0;
    std::string what = expectError<ConfigError>(write(plane(), "dem.tif"), opt, "coarser than the allowed 10 m");
    EXPECT_NE(what.find("terrain.ingest.max_resolution_m"), std::string::npos);
}
