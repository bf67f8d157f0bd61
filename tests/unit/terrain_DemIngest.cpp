// DEM ingest: every kind of bad input gives one clear error naming the file and the fix; good
// inputs are reprojected, cropped and hole-filled as asked. The files are built in the test.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "terrain/DemIngest.hpp"
#include "terrain/RasterIo.hpp"
#include "tests/support/GeographicDem.hpp"

using namespace rockslide;
namespace fs = std::filesystem;
using rockslide::testing::GeographicDem;

namespace {

// A mask from rows of '1' (free) and '0' (blocked), north row first.
std::vector<char> mask(const std::vector<std::string>& rows) {
    std::vector<char> m;
    for (const auto& r : rows)
        for (char ch : r) m.push_back(ch == '1');
    return m;
}

// Every window, by brute force: the largest free one containing `required` (ties: the first in
// the order of largestFreeWindow's scan, i.e. by bottom row, then right column; only the area is
// compared below).
std::optional<CellWindow> bruteForce(const std::vector<char>& m, int cols, int rows,
                                     const std::optional<CellWindow>& required) {
    std::optional<CellWindow> best;
    for (int r0 = 0; r0 < rows; ++r0)
        for (int r1 = r0 + 1; r1 <= rows; ++r1)
            for (int c0 = 0; c0 < cols; ++c0)
                for (int c1 = c0 + 1; c1 <= cols; ++c1) {
                    bool ok = true;
                    for (int r = r0; r < r1 && ok; ++r)
                        for (int c = c0; c < c1 && ok; ++c) ok = m[static_cast<std::size_t>(r) * cols + c] != 0;
                    const CellWindow w{c0, r0, c1, r1};
                    if (!ok || (required && !w.contains(*required))) continue;
                    if (!best || w.cells() > best->cells()) best = w;
                }
    return best;
}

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

TEST(LargestFreeWindow, HandMadeMasks) {
    // All free: the whole grid.
    EXPECT_EQ(largestFreeWindow(std::vector<char>(20, 1), 5, 4), (CellWindow{0, 0, 5, 4}));
    // The classic example: rows 1-2, columns 2-4 (6 cells) beat column 0 (4) and row 2 (5).
    const auto m = mask({"10100",
                         "10111",
                         "11111",
                         "10010"});
    EXPECT_EQ(largestFreeWindow(m, 5, 4), (CellWindow{2, 1, 5, 3}));
    // Constrained: it must hold cell (0, 0) -> column 0 whole; cell (0, 2) -> row 2 whole; the
    // 2 x 2 block (3..4, 1..2) -> the 6-cell answer again.
    EXPECT_EQ(largestFreeWindow(m, 5, 4, CellWindow{0, 0, 1, 1}), (CellWindow{0, 0, 1, 4}));
    EXPECT_EQ(largestFreeWindow(m, 5, 4, CellWindow{0, 2, 1, 3}), (CellWindow{0, 2, 5, 3}));
    EXPECT_EQ(largestFreeWindow(m, 5, 4, CellWindow{3, 1, 5, 3}), (CellWindow{2, 1, 5, 3}));
    // No solution: a required blocked cell, a requirement spanning two free parts, nothing free.
    EXPECT_FALSE(largestFreeWindow(m, 5, 4, CellWindow{1, 0, 2, 1}));
    EXPECT_FALSE(largestFreeWindow(m, 5, 4, CellWindow{0, 0, 3, 1}));
    EXPECT_FALSE(largestFreeWindow(std::vector<char>(6, 0), 3, 2));
    // A wrong-sized mask is a programming error.
    EXPECT_THROW(largestFreeWindow(std::vector<char>(5, 1), 3, 2), std::invalid_argument);
}

TEST(LargestFreeWindow, AgreesWithBruteForceOnRandomMasks) {
    std::mt19937 rng(12345);
    int constrainedSolved = 0, constrainedUnsolvable = 0;
    for (int trial = 0; trial < 400; ++trial) {
        const int cols = 1 + static_cast<int>(rng() % 8), rows = 1 + static_cast<int>(rng() % 7);
        const double pFree = 0.55 + 0.4 * (rng() % 100) / 100.0;
        std::vector<char> m(static_cast<std::size_t>(cols) * rows);
        for (auto& v : m) v = (rng() % 1000) < pFree * 1000;
        std::optional<CellWindow> required;
        if (trial % 2) {
            const int c0 = static_cast<int>(rng() % cols), r0 = static_cast<int>(rng() % rows);
            required = CellWindow{c0, r0, c0 + 1 + static_cast<int>(rng() % (cols - c0)),
                                  r0 + 1 + static_cast<int>(rng() % std::min(2, rows - r0))};
        }
        const auto fast = largestFreeWindow(m, cols, rows, required), slow = bruteForce(m, cols, rows, required);
        ASSERT_EQ(fast.has_value(), slow.has_value()) << "trial " << trial;
        if (required) (fast ? constrainedSolved : constrainedUnsolvable)++;
        if (!fast) continue;
        EXPECT_EQ(fast->cells(), slow->cells()) << "trial " << trial;
        if (required) EXPECT_TRUE(fast->contains(*required));
        for (int r = fast->row0; r < fast->row1; ++r)
            for (int c = fast->col0; c < fast->col1; ++c) EXPECT_TRUE(m[static_cast<std::size_t>(r) * cols + c]);
    }
    // Both kinds of constrained case were met.
    EXPECT_GT(constrainedSolved, 20);
    EXPECT_GT(constrainedUnsolvable, 20);
}

TEST(EdgeNodataMask, BorderConnectedNodataOnly) {
    // NaN at the north-west corner (a wedge of 3 cells), an interior hole of 2 cells touching the
    // wedge only diagonally (4-connectivity: a hole), and one 4-connected to the east border.
    Raster r(6, 5, 0.0, 50.0, 10.0, 1.0);
    const double nan = std::nan("");
    r.at(0, 0) = r.at(1, 0) = r.at(0, 1) = nan;  // wedge
    r.at(1, 1 + 1) = nan;                         // diagonal to (0, 1): interior
    r.at(2, 2) = nan;                             // same hole
    r.at(5, 3) = r.at(4, 3) = nan;                // reaches the east border
    r.at(3, 1) = nan;                             // lone interior cell
    const auto e = edgeNodataMask(r);
    auto at = [&](int c, int row) { return e[static_cast<std::size_t>(row) * 6 + c] != 0; };
    EXPECT_TRUE(at(0, 0) && at(1, 0) && at(0, 1));
    EXPECT_TRUE(at(5, 3) && at(4, 3));
    EXPECT_FALSE(at(1, 2) || at(2, 2) || at(3, 1));
    EXPECT_EQ(std::count(e.begin(), e.end(), char(1)), 5);
}

// The issue's case: a geographic DEM (1 arc-second, a 6-cell hole) reprojected to its UTM zone
// leaves nodata wedges along its edges. With default options it is cropped to the largest
// rectangle free of them and only the file's own hole is filled.
TEST_F(TerrainDemIngest, GeographicDemIsCroppedOffItsReprojectionWedges) {
    const fs::path file = GeographicDem::write(m_dir / "geo.tif");
    DemIngestReport rep;
    Raster dem = ingestDem(file, {}, &rep);
    EXPECT_TRUE(rep.reprojected);
    EXPECT_EQ(dem.epsg(), GeographicDem::kUtmEpsg);
    EXPECT_TRUE(std::none_of(dem.data().begin(), dem.data().end(), [](double v) { return std::isnan(v); }));
    EXPECT_EQ(rep.cropReason, "edge_nodata");
    EXPECT_TRUE(rep.cropped);
    // The wedges: far more than max_hole_cells (25), and all of them cropped, not filled.
    EXPECT_GT(rep.edgeNodataCells, 1000);
    EXPECT_EQ(rep.filledHoles, 1);
    // The 3 x 2 arc-second hole (about 66 m x 62 m) in cells of dem.cellSize(), allowing a cell
    // more on each side for where the output cells fall on it.
    const double holeW = 3 * 30.87 * std::cos(45.05 * M_PI / 180), holeH = 2 * 30.87;
    EXPECT_GE(rep.filledCells, 2);
    EXPECT_LE(rep.filledCells, std::lround((holeW / dem.cellSize() + 2) * (holeH / dem.cellSize() + 2)));
    // The hole is filled close to the field (smooth relief, IDW).
    const auto hole = transformPoints({{GeographicDem::west() + (GeographicDem::kHoleCol + 1.5) * GeographicDem::kArcSecond,
                                        GeographicDem::north() - (GeographicDem::kHoleRow + 1.0) * GeographicDem::kArcSecond}},
                                      4326, GeographicDem::kUtmEpsg)
                          .front();
    const double lonH = GeographicDem::west() + (GeographicDem::kHoleCol + 1.5) * GeographicDem::kArcSecond;
    const double latH = GeographicDem::north() - (GeographicDem::kHoleRow + 1.0) * GeographicDem::kArcSecond;
    EXPECT_NEAR(dem.sample(hole[0], hole[1]), GeographicDem::elevation(lonH, latH), 2.0);
    // Nearly as large as the rectangle inscribed in the footprint: the reprojection's bilinear
    // kernel needs both neighbours, so the valid data ends up to a cell inside the footprint,
    // and the crop is on whole cells: at most 3 cells short on each axis.
    const auto in = GeographicDem::inscribedUtm();
    const double w = rep.extent[2] - rep.extent[0], h = rep.extent[3] - rep.extent[1];
    EXPECT_GE(w, in[2] - in[0] - 3 * dem.cellSize()) << "inscribed width " << in[2] - in[0];
    EXPECT_GE(h, in[3] - in[1] - 3 * dem.cellSize()) << "inscribed height " << in[3] - in[1];
    // And inside the footprint: the centre of every corner cell of the crop maps back into the
    // file's lon/lat box (a cell is valid when its centre is inside; its outer half may not be).
    const double e = 0.5 * dem.cellSize();
    for (const auto& p : transformPoints({{rep.extent[0] + e, rep.extent[1] + e}, {rep.extent[2] - e, rep.extent[1] + e},
                                          {rep.extent[0] + e, rep.extent[3] - e}, {rep.extent[2] - e, rep.extent[3] - e}},
                                         GeographicDem::kUtmEpsg, 4326)) {
        EXPECT_GT(p[0], GeographicDem::west());
        EXPECT_LT(p[0], GeographicDem::east());
        EXPECT_GT(p[1], GeographicDem::south());
        EXPECT_LT(p[1], GeographicDem::north());
    }
    // The report: the uncropped extent is GDAL's box around the whole footprint.
    EXPECT_LT(rep.uncroppedExtent[0], rep.extent[0]);
    EXPECT_GT(rep.uncroppedExtent[2], rep.extent[2]);
    EXPECT_GT(rep.dataCellsCropped, 0);
    const auto j = rep.toJson();
    EXPECT_EQ(j["crop"]["reason"], "edge_nodata");
    EXPECT_EQ(j["crop"]["edge_nodata_cells"], rep.edgeNodataCells);
    EXPECT_TRUE(j["crop"]["contain_extent"].is_null());
}

namespace {

// A square of `half` m around a UTM point, as a WGS 84 polygon.
PolygonFeature squareAround(double x, double y, double half) {
    PolygonFeature f;
    f.ring = transformPoints({{x - half, y - half}, {x + half, y - half}, {x + half, y + half}, {x - half, y + half}},
                             GeographicDem::kUtmEpsg, 4326);
    return f;
}

std::array<double, 4> utmBox(const PolygonFeature& f) {
    std::array<double, 4> b{1e300, 1e300, -1e300, -1e300};
    for (const auto& p : transformPoints(f.ring, 4326, GeographicDem::kUtmEpsg))
        b = {std::min(b[0], p[0]), std::min(b[1], p[1]), std::max(b[2], p[0]), std::max(b[3], p[1])};
    return b;
}

bool inside(const std::array<double, 4>& box, const std::array<double, 4>& extent) {
    return box[0] >= extent[0] && box[1] >= extent[1] && box[2] <= extent[2] && box[3] <= extent[3];
}

}  // namespace

// terrain.ingest.contain: the crop keeps what the user's files hold, or says why it cannot.
TEST_F(TerrainDemIngest, ContainKeepsTheFeaturesOrSaysWhichExtentIsValid) {
    const fs::path file = GeographicDem::write(m_dir / "geo.tif");
    DemIngestReport free;
    Raster whole = ingestDem(file, {}, &free);
    const double cell = whole.cellSize();

    // A release polygon (GeoPackage, WGS 84) near the middle of the west edge, 1.5 to 2.5 arc
    // seconds inside the footprint: the tilted edge lies west of the free crop there.
    PolygonFeature west;
    const double latMid = 0.5 * (GeographicDem::north() + GeographicDem::south());
    const double a = GeographicDem::kArcSecond;
    west.ring = {{GeographicDem::west() + 1.5 * a, latMid - 4 * a},
                 {GeographicDem::west() + 2.5 * a, latMid - 4 * a},
                 {GeographicDem::west() + 2.5 * a, latMid + 4 * a},
                 {GeographicDem::west() + 1.5 * a, latMid + 4 * a}};
    const fs::path westFile = m_dir / "release.gpkg";
    writePolygonsGpkg({west}, 4326, westFile, "release", {});
    const auto westBox = utmBox(west);
    ASSERT_LT(westBox[0], free.extent[0]) << "the polygon must lie west of the free crop for this test to mean anything";
    DemIngestOptions opt;
    opt.contain = {westFile};
    DemIngestReport kept;
    Raster dem = ingestDem(file, opt, &kept);
    EXPECT_EQ(kept.cropReason, "edge_nodata");
    EXPECT_TRUE(inside(westBox, kept.extent));
    EXPECT_TRUE(std::none_of(dem.data().begin(), dem.data().end(), [](double v) { return std::isnan(v); }));
    EXPECT_LT(static_cast<long>(kept.cols) * kept.rows, static_cast<long>(free.cols) * free.rows);
    ASSERT_TRUE(kept.containExtent);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR((*kept.containExtent)[i], westBox[i], 1e-3);
    EXPECT_EQ(kept.toJson()["crop"]["contain"][0], westFile.string());

    // A raster counts by its valid cells: a thickness grid over the whole uncropped extent, valid
    // only in a block in the middle, keeps the free crop (its extent would reach the wedges).
    Raster thickness(static_cast<int>((free.uncroppedExtent[2] - free.uncroppedExtent[0]) / 30.0),
                     static_cast<int>((free.uncroppedExtent[3] - free.uncroppedExtent[1]) / 30.0),
                     free.uncroppedExtent[0], free.uncroppedExtent[3], 30.0, std::nan(""));
    thickness.setEpsg(GeographicDem::kUtmEpsg);
    for (int r = 60; r < 80; ++r)
        for (int c = 60; c < 90; ++c) thickness.at(c, r) = 12.0;
    opt.contain = {write(thickness, "thickness.tif")};
    DemIngestReport byCells;
    ingestDem(file, opt, &byCells);
    EXPECT_EQ(byCells.extent, free.extent);
    EXPECT_NEAR((*byCells.containExtent)[0], thickness.originX() + 60 * 30.0, 1e-6);
    EXPECT_NEAR((*byCells.containExtent)[3], thickness.originY() - 60 * 30.0, 1e-6);

    // A polygon (GeoJSON) in the wedge at the north-west corner of the reprojected grid: no
    // rectangle free of edge nodata holds it. The error names the DEM, the key, where the
    // features lie and the extent that would be valid.
    const PolygonFeature wedge = squareAround(free.uncroppedExtent[0] + 1.5 * cell, free.uncroppedExtent[3] - 1.5 * cell, 10.0);
    std::string coords;
    for (const auto& p : wedge.ring) coords += fmt::format("[{:.9f}, {:.9f}], ", p[0], p[1]);
    coords += fmt::format("[{:.9f}, {:.9f}]", wedge.ring[0][0], wedge.ring[0][1]);
    opt.contain = {westFile, writeText("path.geojson", R"({"type": "FeatureCollection", "features": [{"type": "Feature",
        "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[)" + coords + "]]}}]}")};
    std::string what = expectError<ConfigError>(file, opt, "terrain.ingest.contain");
    EXPECT_NE(what.find("path.geojson"), std::string::npos) << what;
    // The file that is the trouble is named: the release fits on its own, the path does not.
    EXPECT_NE(what.find("on its own, no such rectangle holds " + (m_dir / "path.geojson").string() + " (its features in"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find("holds " + westFile.string()), std::string::npos) << what;
    EXPECT_NE(what.find("the largest rectangle free of edge nodata is " +
                        fmt::format("[{:.1f}, {:.1f}, {:.1f}, {:.1f}]", free.extent[0], free.extent[1], free.extent[2],
                                    free.extent[3])),
              std::string::npos)
        << what;
    // Where the features lie: the box around both files' features.
    const auto wedgeBox = utmBox(wedge);
    EXPECT_NE(what.find(fmt::format("lie in [{:.1f}, {:.1f}, {:.1f}, {:.1f}]", std::min(westBox[0], wedgeBox[0]),
                                    std::min(westBox[1], wedgeBox[1]), std::max(westBox[2], wedgeBox[2]),
                                    std::max(westBox[3], wedgeBox[3]))),
              std::string::npos)
        << what;

    // Features off the DEM altogether.
    PolygonFeature away = west;
    for (auto& p : away.ring) p[0] -= 0.1;
    writePolygonsGpkg({away}, 4326, m_dir / "away.gpkg", "release", {});
    opt.contain = {m_dir / "away.gpkg"};
    expectError<ConfigError>(file, opt, "outside the DEM's extent");
}

TEST_F(TerrainDemIngest, DomainOverTheEdgeNodataSaysWhichExtentIsValid) {
    const fs::path file = GeographicDem::write(m_dir / "geo.tif");
    DemIngestReport free;
    ingestDem(file, {}, &free);
    DemIngestOptions opt;
    opt.domain = free.uncroppedExtent;
    std::string what = expectError<ConfigError>(file, opt, "terrain.ingest.domain");
    EXPECT_NE(what.find("cells of edge nodata"), std::string::npos) << what;
    EXPECT_NE(what.find(fmt::format("give a domain inside [{:.1f}, {:.1f}, {:.1f}, {:.1f}]", free.extent[0],
                                    free.extent[1], free.extent[2], free.extent[3])),
              std::string::npos)
        << what;
    // The valid extent itself is accepted and gives the automatic crop's DEM.
    opt.domain = free.extent;
    DemIngestReport byDomain;
    ingestDem(file, opt, &byDomain);
    EXPECT_EQ(byDomain.cropReason, "domain");
    EXPECT_EQ(byDomain.extent, free.extent);
    EXPECT_EQ(byDomain.filledCells, free.filledCells);
}

TEST_F(TerrainDemIngest, WithoutEdgeNodataContainOnlyChecks) {
    // The projected plane has no nodata: contain inside it changes nothing, bit for bit.
    const fs::path file = write(plane(), "dem.tif");
    DemIngestReport plain, with;
    const Raster a = ingestDem(file, {}, &plain);
    PolygonFeature f;
    f.ring = {{416300.0, 3490400.0}, {416600.0, 3490400.0}, {416600.0, 3490700.0}};
    writePolygonsGpkg({f}, 32648, m_dir / "release.gpkg", "release", {});
    DemIngestOptions opt;
    opt.contain = {m_dir / "release.gpkg"};
    const Raster b = ingestDem(file, opt, &with);
    EXPECT_EQ(a.data(), b.data());
    EXPECT_EQ(with.cropReason, "none");
    EXPECT_FALSE(with.cropped);
    EXPECT_EQ(with.edgeNodataCells, 0);
}

TEST_F(TerrainDemIngest, ProjectedDemWithARaggedMarginIsCroppedWithoutResampling) {
    // A projected DEM whose west margin is ragged (nodata 1 to 3 cells deep, touching the border)
    // and whose north-east corner is missing: the crop drops them, and keeps the values as read.
    Raster src = plane();
    for (int r = 0; r < src.rows(); ++r)
        for (int c = 0; c < 1 + r % 3; ++c) src.at(c, r) = std::nan("");
    for (int r = 0; r < 4; ++r)
        for (int c = 36; c < 40; ++c) src.at(c, r) = std::nan("");
    src.at(20, 15) = std::nan("");  // an interior hole: filled, not cropped
    DemIngestReport rep;
    const fs::path file = write(src, "ragged.tif");
    const Raster dem = ingestDem(file, {}, &rep);
    EXPECT_FALSE(rep.reprojected);
    EXPECT_EQ(rep.cropReason, "edge_nodata");
    EXPECT_EQ(rep.edgeNodataCells, 10 * 1 + 10 * 2 + 10 * 3 + 16);
    EXPECT_EQ(rep.filledHoles, 1);
    EXPECT_EQ(rep.filledCells, 1);
    // Columns 3..35 over all 30 rows (990 cells) beat columns 3..39 below the corner (37 x 26 = 962).
    EXPECT_EQ(dem.cols(), 33);
    EXPECT_EQ(dem.rows(), 30);
    EXPECT_DOUBLE_EQ(dem.minX(), src.minX() + 3 * 30.0);
    const Raster asRead = readRaster(file);
    for (int r = 0; r < dem.rows(); ++r)
        for (int c = 0; c < dem.cols(); ++c)
            if (!(c + 3 == 20 && r == 15)) ASSERT_EQ(dem.at(c, r), asRead.at(c + 3, r)) << c << ", " << r;
    EXPECT_EQ(rep.dataCellsCropped, 40 * 30 - rep.edgeNodataCells - 1 - 33 * 30 + 1);

    // A domain that does not hold the contain features is refused, naming both keys.
    PolygonFeature f;
    f.ring = {{src.minX() + 100, src.maxY() - 100}, {src.minX() + 200, src.maxY() - 100}, {src.minX() + 200, src.maxY() - 200}};
    writePolygonsGpkg({f}, 32648, m_dir / "release.gpkg", "release", {});
    DemIngestOptions opt;
    opt.contain = {m_dir / "release.gpkg"};
    opt.domain = std::array<double, 4>{src.minX() + 300, src.minY(), src.minX() + 900, src.maxY() - 300};
    const std::string what = expectError<ConfigError>(file, opt, "terrain.ingest.domain");
    EXPECT_NE(what.find("does not contain the features"), std::string::npos) << what;
    EXPECT_NE(what.find("terrain.ingest.contain"), std::string::npos) << what;
}
