// The observation's numbers against a run: each scalar against its metrics.json key (path
// run-out, with the straight-line one where the site has no path), the point records at their
// cells (arrival = the first snapshot of moving debris, max speed = the cell's largest), by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "diagnosis/ScalarComparison.hpp"
#include "terrain/RasterIo.hpp"
#include "tests/support/Scratch.hpp"

using namespace rockslide;
namespace fs = std::filesystem;

namespace {

class ScalarComparisonTest : public ::testing::Test {
  protected:
    void SetUp() override {
        m_dir = rockslide::testing::freshScratchDir("scalars");
        m_grid = rockslide::testing::utm48Grid(10, 10, 450000, 3500000, 30.0);
    }
    void TearDown() override { fs::remove_all(m_dir); }
    Observation observe(const std::string& yaml) const {
        std::ofstream(m_dir / "observation.yaml") << yaml;
        return Observation::read(m_dir, m_grid);
    }
    fs::path m_dir;
    Raster m_grid;
};

}  // namespace

TEST_F(ScalarComparisonTest, EachScalarAgainstItsMetricsKey) {
    const Observation o = observe(
        "runout_m: 4170\nrunout_m_sigma: 50\nfall_height_m: 1360\ndeposit_area_m2: 1.5e6\n"
        "duration_s: 115\nduration_s_sigma: 10\n");
    const nlohmann::json metrics = {{"path_runout_m", 4000.0},       {"runout_m", 3900.0},
                                    {"path_fall_height_m", nullptr}, {"fall_height_m", 1300.0},
                                    {"deposit_area_m2", 1.2e6},      {"duration_s", nullptr}};
    const auto c = compareScalars(o, metrics);
    ASSERT_EQ(c.size(), 4u);
    const nlohmann::json j = toJson(c);
    EXPECT_EQ(j["runout_m"]["simulated_key"], "path_runout_m");
    EXPECT_DOUBLE_EQ(j["runout_m"]["difference"].get<double>(), -170);
    EXPECT_DOUBLE_EQ(j["runout_m"]["z_score"].get<double>(), -3.4);
    // No path fall height (a site without a path): the straight-line one.
    EXPECT_EQ(j["fall_height_m"]["simulated_key"], "fall_height_m");
    EXPECT_DOUBLE_EQ(j["fall_height_m"]["difference"].get<double>(), -60);
    EXPECT_TRUE(j["fall_height_m"]["z_score"].is_null());
    EXPECT_DOUBLE_EQ(j["deposit_area_m2"]["difference"].get<double>(), -0.3e6);
    // A run that never came to rest has no duration: nothing to compare.
    EXPECT_TRUE(j["duration_s"]["simulated_value"].is_null());
    EXPECT_TRUE(j["duration_s"]["difference"].is_null());
    EXPECT_FALSE(j.contains("deposit_volume_m3"));
}

TEST_F(ScalarComparisonTest, PointsAtTheirCells) {
    // Cell (3, 2): speeds 0, 0.5, 5, 2 m/s at t = 0, 2, 4, 6 s: moving (>= 1 m/s) from 4 s.
    std::vector<Raster> fields(4, m_grid.likeThis(0.0));
    const double speeds[] = {0.0, 0.5, 5.0, 2.0};
    for (int k = 0; k < 4; ++k) fields[k].at(3, 2) = speeds[k];
    Raster maxSpeed = m_grid.likeThis(0.0);
    maxSpeed.at(3, 2) = 5.0;
    const double x = 450000 + 3.5 * 30, y = 3500000 - 2.2 * 30;  // inside cell (3, 2)
    const Observation o =
        observe(fmt::format("points:\n  - {{name: A, x: {}, y: {}, arrival_s: 3, arrival_s_sigma: "
                            "0.5, max_speed_m_s: 8}}\n"
                            "  - {{name: B, x: 450015, y: 3499985, arrival_s: 1}}\n",
                            x, y));
    const nlohmann::json j = comparePoints(o, maxSpeed, fields, {0, 2, 4, 6}, 1.0);
    ASSERT_EQ(j.size(), 2u);
    EXPECT_EQ(j[0]["name"], "A");
    EXPECT_DOUBLE_EQ(j[0]["arrival"]["simulated_value"].get<double>(), 4.0);
    EXPECT_DOUBLE_EQ(j[0]["arrival"]["difference"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(j[0]["arrival"]["z_score"].get<double>(), 2.0);
    EXPECT_DOUBLE_EQ(j[0]["max_speed"]["simulated_value"].get<double>(), 5.0);
    EXPECT_DOUBLE_EQ(j[0]["max_speed"]["difference"].get<double>(), -3.0);
    EXPECT_TRUE(j[0]["max_speed"]["z_score"].is_null());
    // B's cell never sees moving debris: no simulated arrival; it records no speed.
    EXPECT_TRUE(j[1]["arrival"]["simulated_value"].is_null());
    EXPECT_TRUE(j[1]["arrival"]["difference"].is_null());
    EXPECT_TRUE(j[1]["max_speed"]["observed_value"].is_null());
    EXPECT_DOUBLE_EQ(j[1]["max_speed"]["simulated_value"].get<double>(), 0.0);
}
