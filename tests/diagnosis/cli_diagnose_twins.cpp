// The diagnosis through the CLI on the chute (configs/diagnosis-chute.yaml, ~5 s a run): a null
// twin is diagnosed `none` from the seed ensemble alone; a twin with a withheld effect is
// diagnosed with that effect first and most of its gap closed; neither diagnosis can read the
// truth (it is moved away before the diagnosis runs, and the report names no truth file); bad
// observations and options fail before any simulation with the file or option named.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/support/Cli.hpp"
#include "tests/support/TestPaths.hpp"
#include "tests/support/Scratch.hpp"

namespace fs = std::filesystem;
using rockslide::testing::runCli;

namespace {
const std::string kConfig = std::string(ROCKSLIDE_SOURCE_DIR) + "/configs/diagnosis-chute.yaml";

fs::path scratch() {
    static const fs::path d = rockslide::testing::freshScratchDir("diagnose");
    return d;
}

nlohmann::json readJson(const fs::path& p) {
    std::ifstream in(p);
    return nlohmann::json::parse(in);
}

// Makes the twin, moves its truth out of reach, diagnoses it; returns diagnosis.json and the truth.
std::pair<nlohmann::json, nlohmann::json> twinAndDiagnose(const std::string& effect, int seed) {
    const fs::path d = scratch();
    const std::string name = effect + "-" + std::to_string(seed);
    const fs::path obs = d / "twins" / name;
    auto r = runCli("twin " + kConfig + " --effect " + effect + " --seed " + std::to_string(seed) + " --out " + obs.string());
    EXPECT_EQ(r.code, 0) << r.output;
    const fs::path truthFile = obs.string() + ".truth.json";
    EXPECT_TRUE(fs::exists(truthFile));
    EXPECT_TRUE(fs::exists(obs / "deposit_thickness.tif"));
    EXPECT_TRUE(fs::exists(obs / "observation.yaml"));
    // The observation folder holds the observation's files only.
    for (const auto& e : fs::directory_iterator(obs))
        EXPECT_TRUE(e.path().filename() == "deposit_thickness.tif" || e.path().filename() == "observation.yaml")
            << e.path();
    fs::create_directories(d / "truth");
    fs::rename(truthFile, d / "truth" / (name + ".truth.json"));
    const nlohmann::json truth = readJson(d / "truth" / (name + ".truth.json"));
    r = runCli("diagnose " + kConfig + " --observation " + obs.string() + " --out " + (d / "diag" / name).string() +
               " --jobs 2");
    EXPECT_EQ(r.code, 0) << r.output;
    const nlohmann::json diag = readJson(d / "diag" / name / "diagnosis.json");
    EXPECT_TRUE(fs::exists(d / "diag" / name / "diagnosis.md"));
    EXPECT_EQ(diag.dump().find("truth"), std::string::npos) << "the report names a truth file";
    return {diag, truth};
}
}  // namespace

TEST(CliDiagnose, ANullTwinIsWithinTheNoise) {
    const auto [diag, truth] = twinAndDiagnose("none", 2);
    EXPECT_EQ(truth["effect"], "none");
    EXPECT_EQ(diag["effect"], "none");
    for (const char* key : {"candidates", "zones", "noise_floor", "provenance", "misfit_before", "mass_along_path"})
        EXPECT_TRUE(diag.contains(key)) << key;
    EXPECT_EQ(diag["simulations"], 4);  // the seed ensemble alone: no candidate runs within the noise
    EXPECT_LE(diag["misfit_before"]["chi2"].get<double>(), diag["noise_floor"]["chi2_noise_quantile"].get<double>());
    if (!HasFailure()) fs::remove_all(scratch());  // each test is its own process: its own scratch
}

TEST(CliDiagnose, AWithheldEffectIsNamedAndClosed) {
    const auto [diag, truth] = twinAndDiagnose("calibration", 1);
    EXPECT_EQ(diag["effect"], "calibration") << diag["candidates"].dump(1);
    const auto& top = diag["candidates"][0];
    EXPECT_EQ(top["effect"], "calibration");
    EXPECT_GE(top["closed_fraction"].get<double>(), 0.7);
    // The fitted friction change has the truth's sign and is within 25 % of it.
    const double fitted = top["parameters"]["wall_friction_change"].get<double>();
    const double wanted = truth["strength"]["value"].get<double>();
    EXPECT_NEAR(fitted, wanted, 0.25 * std::abs(wanted));
    EXPECT_GT(diag["misfit_before"]["chi2"].get<double>(), diag["noise_floor"]["chi2_noise_quantile"].get<double>());
    for (const char* f : {"residual_maps.png", "mass_along_path.png", "candidates.png"})
        EXPECT_TRUE(fs::exists(scratch() / "diag" / "calibration-1" / "figures" / f)) << f;
    if (!HasFailure()) fs::remove_all(scratch());
}

TEST(CliDiagnose, BadInputFailsBeforeAnyRun) {
    const fs::path d = scratch() / "bad";
    fs::create_directories(d / "empty");
    auto r = runCli("diagnose " + kConfig + " --observation " + (d / "missing").string() + " --out " + (d / "o1").string());
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("missing"), std::string::npos) << r.output;
    r = runCli("diagnose " + kConfig + " --observation " + (d / "empty").string() + " --out " + (d / "o2").string());
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("empty"), std::string::npos) << r.output;
    fs::create_directories(d / "obs");
    std::ofstream(d / "obs" / "observation.yaml") << "runout_m: 400\n";
    r = runCli("diagnose " + kConfig + " --observation " + (d / "obs").string() + " --out " + (d / "o3").string() +
               " --seeds 3");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("--seeds"), std::string::npos) << r.output;
    r = runCli("diagnose " + kConfig + " --observation " + (d / "obs").string() + " --out " + (d / "o4").string() +
               " --set simulate.wall_fiction=0.3");
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("wall_fiction"), std::string::npos) << r.output;
    // Nothing ran: no run folder was made for any of them.
    for (const char* o : {"o1", "o2", "o3", "o4"}) EXPECT_FALSE(fs::exists(d / o / "runs" / "seed-0")) << o;
    r = runCli("twin " + kConfig + " --effect landslide_dam --seed 1 --out " + (d / "t").string());
    EXPECT_NE(r.code, 0);
    EXPECT_NE(r.output.find("--effect"), std::string::npos) << r.output;
    if (!HasFailure()) fs::remove_all(scratch());
}
