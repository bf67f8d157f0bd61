// reprojectOnto: a raster of any grid and CRS onto the DEM's cells. A linear field made in
// another UTM zone comes back at the DEM's cell centres; a fine block keeps its volume on a
// coarser grid; a raster without CRS or of another place is refused with its file named.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "pipeline/Errors.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/RasterReproject.hpp"
#include "tests/support/Scratch.hpp"

using namespace rockslide;
namespace fs = std::filesystem;

namespace {

const double kWest = 450000, kNorth = 3500000;

class RasterReprojectTest : public ::testing::Test {
  protected:
    void SetUp() override {
        m_dir = rockslide::testing::freshScratchDir("reproject");
        m_grid = rockslide::testing::utm48Grid(100, 80, kWest, kNorth, 30.0);
    }
    void TearDown() override { fs::remove_all(m_dir); }
    // A linear field of the EPSG:32648 coordinates (m).
    static double field(double x, double y) {
        return 1.0 + 0.001 * (x - kWest) + 0.002 * (kNorth - y);
    }
    fs::path m_dir;
    Raster m_grid;
};

}  // namespace

TEST_F(RasterReprojectTest, TheSameGridComesBackUnchanged) {
    Raster r = m_grid.likeThis(0.0);
    for (int row = 0; row < r.rows(); ++row)
        for (int c = 0; c < r.cols(); ++c)
            r.at(c, row) = field(r.cellCenterX(c), r.cellCenterY(row));
    r.at(3, 4) = std::nan("");
    writeGeoTiff(r, m_dir / "same.tif");
    const Raster out = reprojectOnto(m_dir / "same.tif", m_grid, Resampling::Average, "fix");
    ASSERT_EQ(out.cols(), m_grid.cols());
    ASSERT_EQ(out.rows(), m_grid.rows());
    EXPECT_EQ(out.epsg(), 32648);
    EXPECT_TRUE(std::isnan(out.at(3, 4)));
    for (int row = 0; row < r.rows(); ++row)
        for (int c = 0; c < r.cols(); ++c)
            if (!(row == 4 && c == 3))
                EXPECT_NEAR(out.at(c, row), r.at(c, row), 1e-5) << c << "," << row;  // Float32 file
}

TEST_F(RasterReprojectTest, AFineBlockKeepsItsVolumeOnACoarserGrid) {
    // 5 m cells; a 2 m thick block 300 m x 300 m shifted 10 m east and 5 m south of the DEM's
    // cell edges: each DEM cell gets 2 m times the fraction of it the block covers.
    Raster fine(600, 480, kWest, kNorth, 5.0, 0.0);
    fine.setEpsg(32648);
    for (int row = 20 * 6 + 1; row < 30 * 6 + 1; ++row)
        for (int c = 10 * 6 + 2; c < 20 * 6 + 2; ++c) fine.at(c, row) = 2.0;
    writeGeoTiff(fine, m_dir / "fine.tif");
    const Raster out = reprojectOnto(m_dir / "fine.tif", m_grid, Resampling::Average, "fix");
    const auto covered = [](int k, int first, double shift) {  // of DEM cell k, along one axis
        const double a = std::max(k * 30.0, first * 30.0 + shift),
                     b = std::min((k + 1) * 30.0, (first + 10) * 30.0 + shift);
        return std::max(0.0, b - a) / 30.0;
    };
    double volume = 0;
    for (int row = 0; row < out.rows(); ++row)
        for (int c = 0; c < out.cols(); ++c) {
            EXPECT_NEAR(out.at(c, row), 2.0 * covered(c, 10, 10.0) * covered(row, 20, 5.0), 1e-9)
                << c << "," << row;
            volume += out.at(c, row) * 900;
        }
    EXPECT_NEAR(volume, 300 * 300 * 2.0, 1e-6);
}

TEST_F(RasterReprojectTest, AFieldMadeInAnotherUtmZoneComesBackOnTheDemCells) {
    // The same linear field sampled on a 10 m grid of UTM zone 47 (EPSG:32647), at each of its
    // cell centres transformed into zone 48.
    const auto corners = transformPoints({{m_grid.minX(), m_grid.minY()},
                                          {m_grid.maxX(), m_grid.maxY()},
                                          {m_grid.minX(), m_grid.maxY()},
                                          {m_grid.maxX(), m_grid.minY()}},
                                         32648, 32647);
    double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
    for (const auto& p : corners) {
        x0 = std::min(x0, p[0]), x1 = std::max(x1, p[0]), y0 = std::min(y0, p[1]),
        y1 = std::max(y1, p[1]);
    }
    const double cell = 10.0;
    x0 = std::floor(x0 / cell) * cell - 100, y1 = std::ceil(y1 / cell) * cell + 100;
    const int cols = static_cast<int>((x1 - x0) / cell) + 20,
              rows = static_cast<int>((y1 - y0) / cell) + 20;
    Raster other(cols, rows, x0, y1, cell, 0.0);
    other.setEpsg(32647);
    std::vector<std::array<double, 2>> centres;
    for (int row = 0; row < rows; ++row)
        for (int c = 0; c < cols; ++c)
            centres.push_back({other.cellCenterX(c), other.cellCenterY(row)});
    const auto in48 = transformPoints(centres, 32647, 32648);
    for (std::size_t k = 0; k < in48.size(); ++k) other.data()[k] = field(in48[k][0], in48[k][1]);
    writeGeoTiff(other, m_dir / "zone47.tif");

    const Raster out = reprojectOnto(m_dir / "zone47.tif", m_grid, Resampling::Average, "fix");
    // A 30 m cell averages about nine 10 m cells of a linear field: its centre's value, to the
    // field's change over a fraction of a source cell (gradient <= 0.0022 m/m).
    double worst = 0;
    for (int row = 0; row < out.rows(); ++row)
        for (int c = 0; c < out.cols(); ++c) {
            ASSERT_TRUE(std::isfinite(out.at(c, row))) << c << "," << row;
            worst = std::max(worst, std::abs(out.at(c, row) - field(m_grid.cellCenterX(c),
                                                                    m_grid.cellCenterY(row))));
        }
    EXPECT_LT(worst, 0.012);
}

TEST_F(RasterReprojectTest, ARasterWithoutCrsIsRefused) {
    Raster r = m_grid.likeThis(1.0);
    r.setEpsg(0);
    r.setCrsWkt("");
    writeGeoTiff(r, m_dir / "nocrs.tif");
    try {
        reprojectOnto(m_dir / "nocrs.tif", m_grid, Resampling::Average, "fix");
        FAIL() << "no error";
    } catch (const IoError& e) {
        const std::string w = e.what();
        EXPECT_NE(w.find("nocrs.tif"), std::string::npos) << w;
        EXPECT_NE(w.find("no coordinate reference system"), std::string::npos) << w;
        EXPECT_NE(w.find("gdal_edit.py -a_srs"), std::string::npos) << w;
    }
}

TEST_F(RasterReprojectTest, ARasterOfAnotherPlaceIsRefused) {
    Raster r(50, 50, kWest + 200000, kNorth, 30.0, 1.0);
    r.setEpsg(32648);
    writeGeoTiff(r, m_dir / "elsewhere.tif");
    try {
        reprojectOnto(m_dir / "elsewhere.tif", m_grid, Resampling::Average, "fix");
        FAIL() << "no error";
    } catch (const IoError& e) {
        const std::string w = e.what();
        EXPECT_NE(w.find("elsewhere.tif"), std::string::npos) << w;
        EXPECT_NE(w.find("does not overlap the DEM grid"), std::string::npos) << w;
    }
}
