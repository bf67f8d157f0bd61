// The observation folder (docs/observation.md): scalars alone are an observation; a thickness
// raster is split into deposit and erosion on the DEM grid; an outline in WGS 84 or in the DEM's
// CRS lands on the grid; every bad folder is one error naming the file, the key and the fix.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "analysis/Polygons.hpp"
#include "diagnosis/Observation.hpp"
#include "pipeline/Errors.hpp"
#include "terrain/RasterIo.hpp"
#include "tests/support/Scratch.hpp"

using namespace rockslide;
namespace fs = std::filesystem;

namespace {

const double kWest = 450000, kNorth = 3500000;

class ObservationTest : public ::testing::Test {
  protected:
    void SetUp() override {
        m_dir = rockslide::testing::freshScratchDir("observation");
        m_grid = rockslide::testing::utm48Grid(40, 30, kWest, kNorth, 30.0);
    }
    void TearDown() override { fs::remove_all(m_dir); }
    void write(const std::string& name, const std::string& text) const {
        std::ofstream(m_dir / name) << text;
    }
    // The message of the error read() throws (empty when none).
    std::string errorOf() const {
        try {
            Observation::read(m_dir, m_grid);
        } catch (const Error& e) {
            return e.what();
        }
        return "";
    }
    static bool has(const std::string& text, const std::string& part) {
        return text.find(part) != std::string::npos;
    }
    fs::path m_dir;
    Raster m_grid;
};

}  // namespace

TEST_F(ObservationTest, ScalarsAloneAreAnObservation) {
    write("observation.yaml",
          "runout_m: 4170\nrunout_m_sigma: 50\nfall_height_m: 1360\ndeposit_volume_m3: 4.9e7\n"
          "deposit_volume_m3_sigma: 1.5e7\ndeposit_area_m2: 1.5e6\nduration_s: 115\n"
          "mass_beyond:\n  - {chainage_m: 3500, fraction_at_least: 0.5}\n  - {chainage_m: 4300, "
          "fraction_at_most: 0.05}\n"
          "points:\n  - {name: A, x: 450300, y: 3499700, arrival_s: 40, arrival_s_sigma: 5}\n"
          "  - {name: B, x: 450600, y: 3499500, max_speed_m_s: 60}\n");
    const Observation o = Observation::read(m_dir, m_grid);
    EXPECT_FALSE(o.hasThickness());
    EXPECT_FALSE(o.hasOutline());
    EXPECT_EQ(o.scalars().size(), 5u);
    EXPECT_DOUBLE_EQ(o.scalar("runout_m").value, 4170);
    EXPECT_DOUBLE_EQ(o.scalar("runout_m").sigma, 50);
    EXPECT_DOUBLE_EQ(o.scalar("deposit_volume_m3").sigma, 1.5e7);
    EXPECT_FALSE(o.scalar("fall_height_m").hasSigma());
    EXPECT_DOUBLE_EQ(o.scalar("duration_s").value, 115);
    EXPECT_FALSE(o.scalar("no_such").given());
    ASSERT_EQ(o.massBeyond().size(), 2u);
    EXPECT_DOUBLE_EQ(o.massBeyond()[0].chainage, 3500);
    EXPECT_DOUBLE_EQ(o.massBeyond()[0].atLeast, 0.5);
    EXPECT_TRUE(std::isnan(o.massBeyond()[0].atMost));
    EXPECT_DOUBLE_EQ(o.massBeyond()[1].atMost, 0.05);
    ASSERT_EQ(o.points().size(), 2u);
    EXPECT_EQ(o.points()[0].name, "A");
    EXPECT_DOUBLE_EQ(o.points()[0].arrival.value, 40);
    EXPECT_DOUBLE_EQ(o.points()[0].arrival.sigma, 5);
    EXPECT_FALSE(o.points()[0].maxSpeed.given());
    EXPECT_DOUBLE_EQ(o.points()[1].maxSpeed.value, 60);
    EXPECT_EQ(o.toJson()["scalars"]["runout_m"]["sigma"], 50);
}

TEST_F(ObservationTest, NegativeThicknessIsErosionKeptApartFromTheDeposit) {
    Raster t = m_grid.likeThis(0.0);
    t.at(5, 5) = 3.0;
    t.at(6, 5) = -2.5;
    t.at(7, 5) = std::nan("");
    writeGeoTiff(t, m_dir / "deposit_thickness.tif");
    write("observation.yaml", "thickness_sigma_m: 0.8\n");
    const Observation o = Observation::read(m_dir, m_grid);
    ASSERT_TRUE(o.hasThickness());
    EXPECT_DOUBLE_EQ(o.thicknessSigma(), 0.8);
    EXPECT_DOUBLE_EQ(o.deposit().at(5, 5), 3.0);
    EXPECT_DOUBLE_EQ(o.erosion().at(5, 5), 0.0);
    EXPECT_DOUBLE_EQ(o.deposit().at(6, 5), 0.0);
    EXPECT_DOUBLE_EQ(o.erosion().at(6, 5), 2.5);
    EXPECT_TRUE(std::isnan(o.deposit().at(7, 5)));
    EXPECT_TRUE(std::isnan(o.erosion().at(7, 5)));
    EXPECT_DOUBLE_EQ(o.deposit().at(0, 0), 0.0);
    EXPECT_EQ(o.deposit().cols(), m_grid.cols());
}

TEST_F(ObservationTest, AnOutlineInTheDemCrsOrInWgs84LandsOnTheGrid) {
    // A 300 m x 300 m square, once with the crs member of the DEM's CRS.
    const std::vector<Polygon> square = {{{{kWest + 300, kNorth - 600},
                                           {kWest + 600, kNorth - 600},
                                           {kWest + 600, kNorth - 300},
                                           {kWest + 300, kNorth - 300}},
                                          {}}};
    write("deposit_outline.geojson", toGeoJson(square, 32648).dump());
    Observation o = Observation::read(m_dir, m_grid);
    ASSERT_TRUE(o.hasOutline());
    EXPECT_NEAR(area(o.outline()[0]), 90000, 1e-6);
    // The same square in longitude, latitude without a crs member (RFC 7946).
    std::vector<std::array<double, 2>> pts;
    for (const auto& [x, y] : square[0].exterior) pts.push_back({x, y});
    const auto ll = transformPoints(pts, 32648, 4326);
    nlohmann::json ring = nlohmann::json::array();
    for (const auto& p : ll) ring.push_back({p[0], p[1]});
    ring.push_back(ring[0]);
    write("deposit_outline.geojson",
          nlohmann::json({{"type", "Polygon"}, {"coordinates", nlohmann::json::array({ring})}})
              .dump());
    o = Observation::read(m_dir, m_grid);
    ASSERT_EQ(o.outline().size(), 1u);
    EXPECT_NEAR(o.outline()[0].exterior[0].first, kWest + 300, 1e-3);
    EXPECT_NEAR(o.outline()[0].exterior[0].second, kNorth - 600, 1e-3);
    // A projected outline without its crs member is read as longitude, latitude: far away.
    nlohmann::json noCrs = toGeoJson(square, 32648);
    noCrs.erase("crs");
    write("deposit_outline.geojson", noCrs.dump());
    const std::string e = errorOf();
    EXPECT_TRUE(has(e, "deposit_outline.geojson") && has(e, "do not overlap the DEM grid") &&
                has(e, "crs"))
        << e;
}

TEST_F(ObservationTest, AMissingOrEmptyFolderIsRefused) {
    std::string e;
    try {
        Observation::inspect(m_dir / "nope");
    } catch (const IoError& x) {
        e = x.what();
    }
    EXPECT_TRUE(has(e, "nope") && has(e, "observation folder not found")) << e;
    e = errorOf();
    EXPECT_TRUE(has(e, "the observation is empty") && has(e, "observation.yaml")) << e;
    write("observation.yaml", "# nothing yet\n");
    e = errorOf();
    EXPECT_TRUE(has(e, "the observation is empty")) << e;
}

TEST_F(ObservationTest, BadYamlValuesNameTheFileTheKeyAndTheFix) {
    const auto errorFor = [&](const std::string& yaml) {
        write("observation.yaml", yaml);
        return errorOf();
    };
    std::string e = errorFor("runout_m: 4170\nrunnout_sigma: 3\n");
    EXPECT_TRUE(has(e, "observation.yaml") && has(e, "runnout_sigma") && has(e, "unknown key") &&
                has(e, "runout_m_sigma") && has(e, "deposit_volume_m3") && has(e, "mass_beyond"))
        << e;
    e = errorFor("runout_m: -4170\n");
    EXPECT_TRUE(has(e, "runout_m") && has(e, "must be > 0") && has(e, "line 1")) << e;
    e = errorFor("runout_m: 4170 m\n");
    EXPECT_TRUE(has(e, "runout_m") && has(e, "finite number") && has(e, "without a unit")) << e;
    e = errorFor("runout_m: 4170\nrunout_m_sigma: 0\n");
    EXPECT_TRUE(has(e, "runout_m_sigma") && has(e, "must be > 0")) << e;
    e = errorFor("fall_height_m_sigma: 20\n");
    EXPECT_TRUE(has(e, "fall_height_m_sigma") && has(e, "without fall_height_m")) << e;
    e = errorFor("mass_beyond: [{chainage_m: 3500, fraction_at_least: 1.5}]\n");
    EXPECT_TRUE(has(e, "mass_beyond[0].fraction_at_least") && has(e, "[0, 1]")) << e;
    e = errorFor("mass_beyond: [{chainage_m: 3500}]\n");
    EXPECT_TRUE(has(e, "mass_beyond[0]") && has(e, "no fraction")) << e;
    e = errorFor(
        "mass_beyond: [{chainage_m: 3500, fraction_at_least: 0.6, fraction_at_most: 0.4}]\n");
    EXPECT_TRUE(has(e, "exceeds fraction_at_most")) << e;
    e = errorFor("points: [{name: A, x: 1, y: 2, arrival_s: 30}]\n");
    EXPECT_TRUE(has(e, "points.A") && has(e, "outside the DEM grid")) << e;
    e = errorFor("points: [{name: A, x: 450100, y: 3499900, speed: 30}]\n");
    EXPECT_TRUE(has(e, "points[0].speed") && has(e, "max_speed_m_s")) << e;
    e = errorFor("thickness_sigma_m: 0.5\n");
    EXPECT_TRUE(has(e, "thickness_sigma_m") && has(e, "deposit_thickness.tif")) << e;
    e = errorFor("runout_m: [4170\n");
    EXPECT_TRUE(has(e, "observation.yaml") && has(e, "not valid YAML")) << e;
}

TEST_F(ObservationTest, ARasterWithoutCrsOrOfAnotherPlaceIsRefused) {
    Raster t = m_grid.likeThis(1.0);
    t.setEpsg(0);
    t.setCrsWkt("");
    writeGeoTiff(t, m_dir / "deposit_thickness.tif");
    std::string e = errorOf();
    EXPECT_TRUE(has(e, "deposit_thickness.tif") && has(e, "no coordinate reference system")) << e;
    Raster far(10, 10, kWest + 1e5, kNorth, 30.0, 1.0);
    far.setEpsg(32648);
    writeGeoTiff(far, m_dir / "deposit_thickness.tif");
    e = errorOf();
    EXPECT_TRUE(has(e, "deposit_thickness.tif") && has(e, "does not overlap the DEM grid")) << e;
}
