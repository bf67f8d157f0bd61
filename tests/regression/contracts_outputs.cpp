// The file contract (docs/contracts.yaml) against real outputs: the tiny chute pipeline run
// through the CLI (with an observation, so analyse's comparison files appear too), and every
// stage folder compared with the contract: each declared file present, no undeclared file,
// every HDF5 dataset with the declared type, shape, `units` and `description`, no undeclared
// dataset or attribute, every JSON key present with its type and none undeclared. Also: the
// checker finds each kind of mismatch, and CONTRACTS.md is the YAML rendered.
// ROCKSLIDE_CONTRACT_RUN=outputs/<run> checks an existing run folder instead of the tiny chute
// (for example configs/quick.yaml's, which has the Wenjiagou-only files).
#include <gtest/gtest.h>
#include <hdf5.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Hdf5File.hpp"
#include "tests/support/Cli.hpp"
#include "tests/support/Contract.hpp"
#include "tests/support/TestPaths.hpp"

namespace fs = std::filesystem;
using rockslide::Hdf5File;
using rockslide::testing::ContractChecker;

namespace {

const fs::path kSource = ROCKSLIDE_SOURCE_DIR;

YAML::Node contract() { return YAML::LoadFile((kSource / "docs/contracts.yaml").string()); }

int runCli(const std::string& args, std::string& output) {
    const auto r = rockslide::testing::runCli(args);
    output += r.output;
    return r.code;
}

std::string joined(const std::vector<std::string>& v) {
    std::string s;
    for (const auto& x : v) s += "  " + x + "\n";
    return s;
}

}  // namespace

TEST(Contracts, RealStageOutputsHonourTheContract) {
    const YAML::Node c = contract();
    ContractChecker check(c);
    const auto checkRun = [&](const fs::path& run) {
        EXPECT_EQ(joined(check.checkRunFolder(run)), "");
        int stages = 0;
        for (const auto& s : c["stages"]) {
            const auto stage = s.first.as<std::string>();
            if (!fs::exists(run / stage)) {
                EXPECT_TRUE(s.second["when"].IsDefined()) << "no " << stage << " folder in " << run;
                continue;
            }
            ++stages;
            EXPECT_EQ(joined(check.checkStageFolder(stage, fs::canonical(run / stage))), "") << stage;
        }
        EXPECT_GE(stages, 8);
    };
    if (const char* given = std::getenv("ROCKSLIDE_CONTRACT_RUN")) {
        checkRun(given);
        return;
    }
    const fs::path out = fs::temp_directory_path() / ("rockslide_contracts_" + std::to_string(::getpid()));
    fs::remove_all(out);
    const std::string base = (kSource / "configs/tiny_chute.yaml").string() + " --set output_dir=" + out.string();
    std::string log;
    ASSERT_EQ(runCli("run " + base, log), 0) << log;
    const fs::path run = out / "tiny-chute";
    checkRun(run);
    // With an observed deposit (the source's own thickness raster will do), analyse also writes
    // comparison.json and residual_thickness.tif.
    ASSERT_EQ(runCli("run " + base + " --only analyse --set analyse.observation=" +
                         (run / "terrain.site/source_thickness.tif").string(),
                     log),
              0)
        << log;
    ASSERT_TRUE(fs::exists(run / "analyse/comparison.json"));
    EXPECT_EQ(joined(check.checkStageFolder("analyse", fs::canonical(run / "analyse"))), "");
    // With an observation folder (docs/observation.md): the raster and scalars, then scalars alone.
    const fs::path obs = out / "observation";
    fs::create_directories(obs);
    fs::copy_file(run / "terrain.site/source_thickness.tif", obs / "deposit_thickness.tif");
    const auto crown = nlohmann::json::parse(std::ifstream(run / "terrain.site/site.json"))["crown"];
    std::ofstream(obs / "observation.yaml")
        << "runout_m: 300\nrunout_m_sigma: 20\ndeposit_volume_m3: 2000\nduration_s: 2\n"
           "mass_beyond: [{chainage_m: 100, fraction_at_least: 0.5}]\n"
        << fmt::format("points: [{{name: crown, x: {}, y: {}, arrival_s: 1, max_speed_m_s: 10, max_speed_m_s_sigma: 2}}]\n",
                       crown[0].get<double>(), crown[1].get<double>());
    for (int pass = 0; pass < 2; ++pass) {
        if (pass == 1) fs::remove(obs / "deposit_thickness.tif");
        ASSERT_EQ(runCli("run " + base + " --only analyse --set analyse.observation=" + obs.string(), log), 0) << log;
        const auto c = nlohmann::json::parse(std::ifstream(run / "analyse/comparison.json"));
        EXPECT_EQ(c.contains("csi"), pass == 0);
        EXPECT_TRUE(c["scalars"].contains("runout_m"));
        EXPECT_EQ(c.contains("along_path"), pass == 0);
        EXPECT_EQ(c["mass_beyond"].size(), 1u);
        EXPECT_EQ(c["points"].size(), 1u);
        EXPECT_EQ(joined(check.checkStageFolder("analyse", fs::canonical(run / "analyse"))), "") << "pass " << pass;
    }
    // With basal entrainment on, simulate also writes erosion_depth.tif, the entrainment series and
    // summary.json's entrainment.
    ASSERT_EQ(runCli("run " + (kSource / "configs/effects/entrainment-tiny-chute.yaml").string() +
                         " --set output_dir=" + out.string(),
                     log),
              0)
        << log;
    const fs::path eroding = out / "entrainment-tiny-chute";
    ASSERT_TRUE(fs::exists(eroding / "simulate/erosion_depth.tif"));
    for (const char* stage : {"simulate", "analyse"})
        EXPECT_EQ(joined(check.checkStageFolder(stage, fs::canonical(eroding / stage))), "") << stage;
    fs::remove_all(out);
}

// The checker itself: each kind of mismatch is reported, on a file written here.
TEST(Contracts, CheckerReportsEachKindOfMismatch) {
    const YAML::Node c = YAML::Load(R"(
hdf5_root_attributes: {}
every_stage: {files: {}}
stages:
  faux:
    files:
      a.h5:
        format: hdf5
        attributes: {origin_x: {units: m, description: x}}
        datasets:
          /p/position: {type: float64, shape: [n, 3], units: m, description: centres}
          /p/radius: {type: float64, shape: [n], units: m, description: radii}
          /g/*/v: {type: float64, shape: [K], units: m, description: v}
          /g/*/w: {type: float64, shape: [K], units: m, description: w}
      b.json:
        format: json
        keys:
          count: {type: integer, description: how many}
          nested: {type: object, keys: {x: {type: number, description: x}}}
      c.csv: {format: csv, columns: {a: {description: a}, b: {description: b}}}
)");
    const fs::path dir = fs::temp_directory_path() / ("rockslide_contracts_faux_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    const auto writeGood = [&] {
        Hdf5File h(dir / "a.h5", Hdf5File::Mode::Create);
        h.setAttribute("/", "origin_x", 1.0);
        h.write("p/position", std::vector<double>(6), "m", "centres", {2, 3});
        h.write("p/radius", std::vector<double>(2), "m", "radii");
        for (const auto& [g, k] : {std::pair{"a", 2}, std::pair{"b", 3}})  // K is per group
            for (const char* d : {"v", "w"})
                h.write(fmt::format("g/{}/{}", g, d), std::vector<double>(k), "m", d);
        rockslide::writeFileAtomic(dir / "b.json", R"({"count": 2, "nested": {"x": 1.5}})");
        rockslide::writeFileAtomic(dir / "c.csv", "a,b\n1,2\n");
    };
    writeGood();
    ContractChecker check(c);
    EXPECT_EQ(joined(check.checkStageFolder("faux", dir)), "");

    const auto expectProblem = [&](const std::string& what) {
        const auto p = joined(check.checkStageFolder("faux", dir));
        EXPECT_NE(p.find(what), std::string::npos) << "expected \"" << what << "\" in:\n" << p;
        writeGood();
    };
    {
        Hdf5File h(dir / "a.h5", Hdf5File::Mode::ReadWrite);
        h.setAttribute("p/radius", "units", std::string("mm"));
    }
    expectProblem("/p/radius: units \"mm\", contract \"m\"");
    {
        Hdf5File h(dir / "a.h5", Hdf5File::Mode::ReadWrite);
        h.write("p/radius", std::vector<double>(3), "m", "radii");
    }
    expectProblem("/p/radius: dimension 0 (n) is 3, elsewhere in the file 2");
    {
        Hdf5File h(dir / "a.h5", Hdf5File::Mode::ReadWrite);
        h.write("g/b/w", std::vector<double>(4), "m", "w");
    }
    expectProblem("/g/b/w: dimension 0 (K) is 4, elsewhere in the file 3");
    {
        Hdf5File h(dir / "a.h5", Hdf5File::Mode::ReadWrite);
        h.write("p/radius", std::vector<float>(2), "m", "radii");
    }
    expectProblem("/p/radius: type float32, contract float64");
    {
        Hdf5File h(dir / "a.h5", Hdf5File::Mode::ReadWrite);
        h.write("p/extra", std::vector<double>(2), "m", "not declared");
    }
    expectProblem("dataset /p/extra is not in the contract");
    {
        Hdf5File h(dir / "a.h5", Hdf5File::Mode::ReadWrite);
        h.setAttribute("p/position", "colour", std::string("red"));
    }
    expectProblem("/p/position: attribute colour is not in the contract");
    {
        Hdf5File h(dir / "a.h5", Hdf5File::Mode::Create);  // no radius, no root attribute
        h.write("p/position", std::vector<double>(6), "m", "centres", {2, 3});
    }
    expectProblem("dataset /p/radius is missing");
    {
        Hdf5File h(dir / "a.h5", Hdf5File::Mode::Create);
        h.write("p/position", std::vector<double>(6), "m", "centres", {2, 3});
    }
    expectProblem("attribute origin_x is missing");
    {
        Hdf5File h(dir / "a.h5", Hdf5File::Mode::Create);
        h.setAttribute("/", "origin_x", 1.0);
        h.write("p/position", std::vector<double>(6), "m", "centres", {2, 3});
        h.write("p/radius", std::vector<double>(2), "m", "radii");
    }
    {  // a dataset without units (a file from elsewhere: Hdf5File writes none such)
        const hid_t f = H5Fopen((dir / "a.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
        ASSERT_GE(f, 0);
        ASSERT_GE(H5Adelete_by_name(f, "p/position", "units", H5P_DEFAULT), 0);
        H5Fclose(f);
    }
    expectProblem("/p/position: attribute units is missing");
    rockslide::writeFileAtomic(dir / "b.json", R"({"count": 2.5, "nested": {"x": 1.5}})");
    expectProblem("b.json.count: a number, contract integer");
    rockslide::writeFileAtomic(dir / "b.json", R"({"nested": {"x": 1.5, "y": 2}})");
    expectProblem("b.json: key count is missing");
    rockslide::writeFileAtomic(dir / "b.json", R"({"count": 2, "nested": {"x": 1.5, "y": 2}})");
    expectProblem("b.json.nested: key y is not in the contract");
    rockslide::writeFileAtomic(dir / "c.csv", "a,c\n1,2\n");
    expectProblem("c.csv: header \"a,c\", contract \"a,b\"");
    rockslide::writeFileAtomic(dir / "d.txt", "stray");
    expectProblem("faux: d.txt is not in the contract");
    fs::remove(dir / "d.txt");
    fs::remove(dir / "c.csv");
    expectProblem("faux: c.csv is missing");
    fs::remove_all(dir);
}

// CONTRACTS.md is docs/contracts.yaml rendered; a stale copy fails and the fresh one is written
// to the build folder (ROCKSLIDE_UPDATE_CONTRACTS=1 writes it in place).
TEST(Contracts, ContractsMdIsTheYamlRendered) {
    const std::string fresh = rockslide::testing::contractMarkdown(contract());
    const fs::path md = kSource / "CONTRACTS.md";
    if (const char* u = std::getenv("ROCKSLIDE_UPDATE_CONTRACTS"); u && std::string(u) == "1") {
        rockslide::writeFileAtomic(md, fresh);
        return;
    }
    const std::string committed = fs::exists(md) ? rockslide::readFile(md) : std::string();
    if (committed != fresh) {
        const fs::path candidate = fs::path(ROCKSLIDE_BINARY_DIR) / "CONTRACTS.md";
        rockslide::writeFileAtomic(candidate, fresh);
        FAIL() << "CONTRACTS.md is not docs/contracts.yaml rendered; the rendering is in " << candidate
               << " (or rerun with ROCKSLIDE_UPDATE_CONTRACTS=1)";
    }
}
