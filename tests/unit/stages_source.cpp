// The source stage's guard rails, on the tiny chute: a particle count too small for its
// monitoring particles is an error of stage source naming source.particle_count (before: a
// "simulation failed at step 0" from the packer), at validation when the monitors alone
// outnumber the particles, else before packing, once the parts' shares of the source are known.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/Runner.hpp"
#include "pipeline/StageError.hpp"
#include "stages/StageList.hpp"
#include "tests/support/TestPaths.hpp"

using namespace rockslide;
namespace fs = std::filesystem;

namespace {

const std::string kConfig = std::string(ROCKSLIDE_SOURCE_DIR) + "/configs/tiny_chute.yaml";

TEST(SourceStage, MoreMonitorsThanParticlesFailAtValidation) {
    Registry registry;
    registerStages(registry);
    try {
        loadConfig(kConfig, registry, {"source.particle_count=10", "source.monitors=[5, 5, 5]"});
        ADD_FAILURE() << "10 particles with 15 monitors were accepted";
    } catch (const ConfigError& e) {
        EXPECT_EQ(e.keyPath(), "source.particle_count") << e.what();
        EXPECT_NE(std::string(e.what()).find("cannot hold the 15 monitoring particles"), std::string::npos) << e.what();
    }
}

TEST(SourceStage, TooFewParticlesForThePartsIsAnErrorOfStageSource) {
    Registry registry;
    registerStages(registry);
    const fs::path out = fs::temp_directory_path() / "rockslide_stages_source";
    fs::remove_all(out);
    RunRequest r;
    r.configFile = kConfig;
    r.overrides = {"output_dir=" + out.string(), "stages=[terrain.site, terrain.ingest, source]",
                   "source.particle_count=10"};
    std::string needed;
    try {
        Runner(registry).run(r);
        ADD_FAILURE() << "10 particles for monitors [2, 2, 3] in three parts were accepted";
    } catch (const StageError& e) {
        const std::string what = e.what();
        EXPECT_EQ(e.stage(), "source");
        EXPECT_EQ(what.rfind("stage source: source.particle_count = 10", 0), 0u) << what;
        EXPECT_EQ(what.find("simulation failed"), std::string::npos) << what;
        const auto at = what.find("at least ");
        ASSERT_NE(at, std::string::npos) << what;
        needed = what.substr(at + 9, what.find_first_not_of("0123456789", at + 9) - at - 9);
    }
    // The count the message asks for packs.
    r.overrides.back() = "source.particle_count=" + needed;
    EXPECT_NO_THROW(Runner(registry).run(r));
    fs::remove_all(out);
}

// A count that cannot fill the source (issue 19: 200 particles on the reduced Wenjiagou source
// packed to a porosity of -6.4 and went on) is refused naming source.particle_count and a
// count; that count packs to a porosity in [0.25, 0.65]. On the chute, 75 particles pass the
// check before packing and are refused after it (porosity -1.1).
void expectRefusedThenSuggestionPacks(const std::string& config, const std::string& run, long count,
                                      const std::string& expectedWords) {
    Registry registry;
    registerStages(registry);
    const fs::path out = fs::temp_directory_path() / ("rockslide_stages_source_fill_" + run);
    fs::remove_all(out);
    RunRequest r;
    r.configFile = std::string(ROCKSLIDE_SOURCE_DIR) + "/configs/" + config;
    r.overrides = {"output_dir=" + out.string(), "stages=[terrain.site, terrain.ingest, source]",
                   "source.particle_count=" + std::to_string(count)};
    std::string needed;
    try {
        Runner(registry).run(r);
        ADD_FAILURE() << count << " particles were packed into " << config;
    } catch (const StageError& e) {
        const std::string what = e.what();
        EXPECT_EQ(what.rfind("stage source: source.particle_count = " + std::to_string(count) + ": ", 0), 0u) << what;
        EXPECT_NE(what.find(expectedWords), std::string::npos) << what;
        const auto at = what.find("use at least ");
        ASSERT_NE(at, std::string::npos) << what;
        needed = what.substr(at + 13, what.find_first_not_of("0123456789", at + 13) - at - 13);
    }
    r.overrides.back() = "source.particle_count=" + needed;
    ASSERT_NO_THROW(Runner(registry).run(r)) << needed;
    const auto j = nlohmann::json::parse(readFile(out / run / "source" / "source.json"));
    EXPECT_GE(j["porosity"].get<double>(), 0.25) << needed;
    EXPECT_LE(j["porosity"].get<double>(), 0.65) << needed;
    fs::remove_all(out);
}

TEST(SourceStage, TooFewParticlesToFillWenjiagouAreRefusedBeforePacking) {
    expectRefusedThenSuggestionPacks("reduced.yaml", "wenjiagou-reduced", 200, "the largest sphere is already");
}

TEST(SourceStage, TooFewParticlesToFillTheChuteAreRefusedAfterPacking) {
    expectRefusedThenSuggestionPacks("tiny_chute.yaml", "tiny-chute", 75, "the pack's porosity is -1.11");
}

}  // namespace
