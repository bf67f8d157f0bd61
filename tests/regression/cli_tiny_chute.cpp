// The whole pipeline through the `rockslide` CLI on the tiny chute (configs/tiny_chute.yaml:
// 150 bonded particles, 3 s): every stage's outputs appear, headline numbers match the reference
// (same config, same thread count -> same numbers), a second run does nothing, one option
// re-runs only what depends on it, and bad input is refused without touching earlier outputs.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/AtomicFile.hpp"
#include "tests/support/NumericDiff.hpp"
#include "tests/support/Cli.hpp"
#include "tests/support/TestPaths.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

using Result = rockslide::testing::CliResult;
using rockslide::testing::runCli;

const fs::path kOut = fs::temp_directory_path() / "rockslide_cli_tiny_chute";
const std::string kConfig = std::string(ROCKSLIDE_SOURCE_DIR) + "/configs/tiny_chute.yaml";
const std::string kBase = kConfig + " --set output_dir=" + kOut.string();

// Headline numbers of a run, as the reference stores them.
json headline(const fs::path& run) {
    const json s = json::parse(rockslide::readFile(run / "simulate" / "summary.json"));
    const json m = json::parse(rockslide::readFile(run / "analyse" / "metrics.json"));
    return {{"steps", s["steps"]},
            {"peak_speed_m_s", s["peak_speed_m_s"]},
            {"bonds", s["bonds"]},
            {"bonds_broken", s["bonds_broken"]},
            {"final_front_position_m", s["final_front_position_m"]},
            {"runout_m", m["runout_m"]},
            {"fall_height_m", m["fall_height_m"]},
            {"deposit_area_m2", m["deposit_area_m2"]},
            {"deposit_solid_volume_m3", m["deposit_solid_volume_m3"]}};
}

}  // namespace

TEST(CliTinyChute, WholePipelineStalenessAndBadInput) {
    fs::remove_all(kOut);
    const Result first = runCli("run " + kBase);
    ASSERT_EQ(first.code, 0) << first.output;
    const fs::path run = kOut / "tiny-chute";
    for (const char* f : {"terrain.site/dem.tif", "terrain.ingest/dem.tif", "terrain.mesh/mesh.h5",
                          "terrain.mesh/mesh.vtp", "terrain.products/hillshade.tif", "source/source.h5",
                          "simulate/simulation.h5", "simulate/summary.json", "analyse/metrics.json",
                          "analyse/deposit_thickness.tif", "analyse/profiles.csv", "render/fig05_source_parts.png",
                          "render/fig12_positions.png", "render/fig15_broken_bonds.png", "run.json"})
        EXPECT_TRUE(fs::exists(run / f)) << f;
    // The bundled chute went the user's way: written as GIS files (inputs/) and read back by
    // kind files' reader, whose report names the thickness raster it read and the three parts.
    {
        const json si = json::parse(rockslide::readFile(run / "terrain.site" / "site_inputs.json"));
        EXPECT_TRUE(fs::exists(run / "terrain.site" / "inputs" / "dem.tif"));
        ASSERT_TRUE(si.contains("thickness")) << si.dump(1);
        EXPECT_EQ(si["thickness"].value("raster", std::string()), "inputs/release_thickness.tif") << si.dump(1);
        ASSERT_TRUE(si.contains("parts")) << si.dump(1);
        EXPECT_EQ(si["parts"].size(), 3u);
    }

    // Same config and thread count -> the reference numbers (written by the run that made them).
    const fs::path refFile = fs::path(ROCKSLIDE_SOURCE_DIR) / "tests/regression/reference/tiny_chute.json";
    const json now = headline(run);
    ASSERT_TRUE(fs::exists(refFile)) << "no reference; this run gives:\n" << now.dump(2);
    const auto diffs = rockslide::testing::numericDiff(now, json::parse(rockslide::readFile(refFile)), 1e-6);
    for (const auto& d : diffs) ADD_FAILURE() << d;

    // Unchanged: nothing runs.
    const Result second = runCli("run " + kBase);
    ASSERT_EQ(second.code, 0) << second.output;
    EXPECT_NE(second.output.find("nothing to do"), std::string::npos) << second.output;

    // One mesh option: the mesh and what depends on it re-run, nothing upstream or beside it.
    const Result mesh = runCli("run " + kBase + " --set terrain.mesh.target_triangles=2500");
    ASSERT_EQ(mesh.code, 0) << mesh.output;
    for (const char* s : {"[terrain.site] up to date", "[terrain.ingest] up to date", "[source] up to date",
                          "[terrain.mesh] running", "[simulate] running"})
        EXPECT_NE(mesh.output.find(s), std::string::npos) << s << "\n" << mesh.output;

    // Bad input: a clear error naming the key or file, exit code != 0, earlier outputs intact.
    const std::string before = rockslide::readFile(run / "analyse" / "metrics.json");
    const Result nan = runCli("run " + kBase + " --set simulate.wall_friction=.nan");
    EXPECT_EQ(nan.code, 2);
    EXPECT_NE(nan.output.find("simulate.wall_friction"), std::string::npos) << nan.output;
    const Result unit = runCli("run " + kBase + " --set 'simulate.end_time_s=3 min'");
    EXPECT_EQ(unit.code, 2);
    EXPECT_NE(unit.output.find("convert to s"), std::string::npos) << unit.output;
    const Result missing = runCli("run " + kBase + " --set terrain.ingest.dem=/nonexistent/wenjiagou.tif");
    EXPECT_NE(missing.code, 0);
    EXPECT_NE(missing.output.find("/nonexistent/wenjiagou.tif"), std::string::npos) << missing.output;
    EXPECT_EQ(rockslide::readFile(run / "analyse" / "metrics.json"), before);
}

// `rockslide bench wenjiagou CONFIG`: the simulate stage of the config's run, afresh each time
// under <run>-bench, the stages before it cached; the rate printed is the summary's particles x
// loop steps / loop time of that run.
TEST(CliTinyChute, BenchWenjiagouTimesTheSimulateStageAlone) {
    const fs::path out = fs::temp_directory_path() / "rockslide_cli_bench_wenjiagou";
    fs::remove_all(out);
    const std::string args = "bench wenjiagou " + kConfig + " --set output_dir=" + out.string();
    const Result first = runCli(args);
    ASSERT_EQ(first.code, 0) << first.output;
    const fs::path run = out / "tiny-chute-bench";
    EXPECT_TRUE(fs::exists(run / "simulate" / "summary.json"));
    EXPECT_FALSE(fs::exists(run / "analyse")) << "the bench stops at simulate";
    const json s = json::parse(rockslide::readFile(run / "simulate" / "summary.json"));
    const double n = s["n_particles"].get<double>(), steps = s["loop_steps"].get<double>(),
                 loop = s["loop_time_s"].get<double>();
    EXPECT_EQ(s["loop_steps"], s["steps"]);  // a fresh run: the loop took every step
    EXPECT_GT(loop, 0.0);
    EXPECT_LT(loop, s["wall_time_s"].get<double>());  // no reading, settling or writing in it
    EXPECT_NEAR(s["particle_steps_per_s"].get<double>(), n * steps / loop, 1e-9 * n * steps / loop);
    const std::string line = "wenjiagou-bench threads=1 particle_steps_per_s=";
    const auto at = first.output.find(line);
    ASSERT_NE(at, std::string::npos) << first.output;
    EXPECT_NEAR(std::stod(first.output.substr(at + line.size())), n * steps / loop, 1e-3 * n * steps / loop);
    // Again: simulate runs afresh, the source is the cached one.
    const Result second = runCli(args);
    ASSERT_EQ(second.code, 0) << second.output;
    EXPECT_NE(second.output.find("[source] up to date"), std::string::npos) << second.output;
    EXPECT_NE(second.output.find("[simulate] running"), std::string::npos) << second.output;
    // A config without a simulate stage is refused, naming the key.
    const Result bad = runCli(args + " --set 'stages=[terrain.site]'");
    EXPECT_EQ(bad.code, 2) << bad.output;
    EXPECT_NE(bad.output.find("stages"), std::string::npos) << bad.output;
    fs::remove_all(out);
}
