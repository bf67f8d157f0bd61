// The source and simulate stages end to end on a tiny synthetic site built in code: an
// inclined plane (32 deg, dipping south) ending on a flat floor, a 3-part source block on it.
// Checks the contract of source.h5 / simulation.h5 / summary.json, that the mass slides
// downslope after its staged release, and that a run resumed from a checkpoint continues
// bit-identically.
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Hdf5File.hpp"
#include "pipeline/OptionSpec.hpp"
#include "pipeline/Options.hpp"
#include "pipeline/StageContext.hpp"
#include "stages/SimulateStage.hpp"
#include "stages/SourceStage.hpp"
#include "terrain/MeshIo.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/TinMesher.hpp"

using namespace rockslide;
namespace fs = std::filesystem;

namespace {

constexpr double kOriginX = 500000.0, kOriginY = 3490000.0;  // CRS south-west corner
const double kTan = std::tan(32.0 * std::numbers::pi / 180.0);

double ground(double x, double y) { return std::max(100.0, 100.0 + (y - 150.0) * kTan); }  // local

Options defaults(const Stage& stage, const nlohmann::json& overrides) {
    OptionSet set;
    stage.declareOptions(set);
    nlohmann::json j = nlohmann::json::object();
    for (const auto& spec : set.specs()) j[spec.key()] = spec.defaultJson().value_or(nullptr);
    for (auto& [k, v] : overrides.items()) j[k] = v;
    return Options(stage.name(), j);
}

struct Site {
    fs::path root;
    std::map<std::string, fs::path> dirs;
};

// A site part: its name, release and monitors as site.json's release.parts gives them.
struct TestPart {
    std::string name;
    double releaseTime = 0.0;
    std::array<double, 3> velocity{};  // east, north, up
    int monitors = 0;
};

const std::vector<TestPart> kThreeParts = {{"I", 0.0, {}, 2}, {"II", 5.0, {}, 2}, {"III", 10.0, {}, 3}};

// Each test its own folder: ctest runs them side by side. The source block is split into
// bands across y, one per part (part 1 downslope).
Site makeSite(const std::string& name, const std::vector<TestPart>& siteParts = kThreeParts) {
    const int n = static_cast<int>(siteParts.size());
    Site s;
    s.root = fs::temp_directory_path() / ("rockslide_bonds_e2e_" + name);
    fs::remove_all(s.root);
    for (const char* d : {"terrain.site", "terrain.ingest", "terrain.mesh"}) {
        s.dirs[d] = s.root / d;
        fs::create_directories(s.dirs[d]);
    }
    // 300 m x 400 m at 10 m; source block x in [100, 200], y in [250, 350], 20 m thick.
    Raster dem(30, 40, kOriginX, kOriginY + 400.0, 10.0), thick = dem.likeThis(0.0), parts = dem.likeThis(0.0);
    dem.setEpsg(32648);
    dem.setCrsWkt(wktFromEpsg(32648));
    thick.setEpsg(32648);
    thick.setCrsWkt(dem.crsWkt());
    parts.setEpsg(32648);
    parts.setCrsWkt(dem.crsWkt());
    for (int r = 0; r < dem.rows(); ++r)
        for (int c = 0; c < dem.cols(); ++c) {
            const double x = dem.cellCenterX(c) - kOriginX, y = dem.cellCenterY(r) - kOriginY;
            dem.at(c, r) = ground(x, y);
            if (x > 100 && x < 200 && y > 250 && y < 350) {
                thick.at(c, r) = 20.0 / std::cos(32.0 * std::numbers::pi / 180.0);
                parts.at(c, r) = n == 3 ? (y < 283 ? 1 : (y < 316 ? 2 : 3))
                                        : 1 + std::min(n - 1, static_cast<int>((y - 250.0) / (100.0 / n)));
            }
        }
    writeGeoTiff(dem, s.dirs["terrain.ingest"] / "dem.tif");
    writeGeoTiff(thick, s.dirs["terrain.site"] / "source_thickness.tif");
    GeoTiffOptions byte;
    byte.type = RasterType::Byte;
    byte.hasNodata = false;
    writeGeoTiff(parts, s.dirs["terrain.site"] / "source_parts.tif", byte);
    nlohmann::json release = nlohmann::json::array();
    for (int k = 0; k < n; ++k) {
        const TestPart& p = siteParts[static_cast<std::size_t>(k)];
        release.push_back({{"part", k + 1},
                           {"name", p.name},
                           {"release_time_s", p.releaseTime},
                           {"initial_velocity_m_s", p.velocity},
                           {"monitors", p.monitors}});
    }
    nlohmann::json site = {{"kind", "test"},
                           {"epsg", 32648},
                           {"path", {{kOriginX + 150, kOriginY + 350}, {kOriginX + 150, kOriginY + 0}}},
                           {"release", {{"parts", release}}}};
    writeFileAtomic(s.dirs["terrain.site"] / "site.json", site.dump());
    // Wall mesh: the same ground on a 20 m grid, local frame, through mesh.h5's writer.
    TinResult tin;
    tin.originX = kOriginX;
    tin.originY = kOriginY;
    const int nx = 16, m = 21;
    for (int j = 0; j < m; ++j)
        for (int i = 0; i < nx; ++i) tin.mesh.vertices.emplace_back(i * 20.0, j * 20.0, ground(i * 20.0, j * 20.0));
    for (int j = 0; j + 1 < m; ++j)
        for (int i = 0; i + 1 < nx; ++i) {
            const int a = j * nx + i, b = a + 1, c = a + nx, d = c + 1;
            tin.mesh.triangles.push_back({a, b, d});
            tin.mesh.triangles.push_back({a, d, c});
            tin.mesh.surfaceIds.insert(tin.mesh.surfaceIds.end(), {0, 0});
        }
    writeMeshHdf5(tin, s.dirs["terrain.mesh"] / "mesh.h5", {32648, {}});
    return s;
}

void runStage(const Stage& stage, const Options& o, const fs::path& out, const fs::path& scratch,
              const std::map<std::string, fs::path>& inputs) {
    fs::create_directories(out);
    fs::create_directories(scratch);
    Provenance p;
    p.stage = stage.name();
    StageContext ctx(o, out, inputs, scratch, p, 1);
    stage.run(ctx);
}

}  // namespace

TEST(BondsStages, SourceThenSimulateWithResume) {
    Site site = makeSite(::testing::UnitTest::GetInstance()->current_test_info()->name());
    SourceStage source;
    runStage(source, defaults(source, {{"particle_count", 250}, {"monitors", {2, 2, 3}}}), site.root / "source",
             site.root / "scratch_source", site.dirs);
    Hdf5File src(site.root / "source" / "source.h5", Hdf5File::Mode::ReadOnly);
    ASSERT_EQ(src.dims("particles/position"), (std::vector<std::uint64_t>{250, 3}));
    const double porosity = src.numberAttribute("/", "porosity");
    EXPECT_GT(porosity, 0.3);
    EXPECT_LT(porosity, 0.7);
    EXPECT_NEAR(src.numberAttribute("/", "origin_x"), kOriginX, 1e-6);
    const auto part = src.readInts("particles/part");
    const auto pairs = src.readInts("bonds/pairs");
    ASSERT_GT(pairs.size(), 250u);
    for (std::size_t k = 0; k < pairs.size(); k += 2) ASSERT_EQ(part[pairs[k]], part[pairs[k + 1]]);

    auto inputs = site.dirs;
    inputs["source"] = site.root / "source";
    SimulateStage sim;
    const nlohmann::json common = {{"release_times_s", {0.0, 0.3, 0.6}}, {"snapshot_interval_s", 0.5},
                                   {"checkpoint_interval_s", 0.5}, {"stop_kinetic_fraction", 0.0}};
    nlohmann::json full = common;
    full["end_time_s"] = 1.5;
    runStage(sim, defaults(sim, full), site.root / "simA", site.root / "scratchA", inputs);
    nlohmann::json part1 = common;
    part1["end_time_s"] = 1.0;
    runStage(sim, defaults(sim, part1), site.root / "simB1", site.root / "scratchB", inputs);
    runStage(sim, defaults(sim, full), site.root / "simB2", site.root / "scratchB", inputs);  // resumes at 1 s

    Hdf5File a(site.root / "simA" / "simulation.h5", Hdf5File::Mode::ReadOnly);
    Hdf5File b(site.root / "simB2" / "simulation.h5", Hdf5File::Mode::ReadOnly);
    const auto time = a.readDoubles("series/time");
    ASSERT_EQ(time.size(), 16u);  // 0, 0.1, ..., 1.5
    EXPECT_EQ(a.dims("series/monitor_velocity"), (std::vector<std::uint64_t>{16, 7, 3}));
    EXPECT_EQ(a.dims("snapshots/position"), (std::vector<std::uint64_t>{4, 250, 3}));
    EXPECT_EQ(a.readDoubles("series/time"), b.readDoubles("series/time"));
    EXPECT_EQ(a.readDoubles("series/broken_bonds"), b.readDoubles("series/broken_bonds"));
    EXPECT_EQ(a.readDoubles("snapshots/position"), b.readDoubles("snapshots/position"));
    EXPECT_EQ(a.readDoubles("series/max_speed"), b.readDoubles("series/max_speed"));
    // Snapshot k at the first step with t >= k x 0.5 s: late by less than one step, never by
    // more (they used to drift: 0.5002, 1.1002), and the last at the end.
    const auto snapTime = a.readDoubles("snapshots/time");
    const double dt = a.numberAttribute("/", "timestep_s");
    ASSERT_EQ(snapTime.size(), 4u);
    for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_GE(snapTime[k], 0.5 * k - 1e-12) << k;
        EXPECT_LT(snapTime[k], 0.5 * k + dt) << k;
    }
    EXPECT_EQ(snapTime[3], time.back());
    EXPECT_EQ(snapTime, b.readDoubles("snapshots/time"));
    // The part stop times are stored with their definition's stop speed.
    EXPECT_EQ(a.readDoubles("parts/release_time"), (std::vector<double>{0.0, 0.3, 0.6}));
    EXPECT_EQ(a.numberAttribute("parts/stop_time", "stop_speed_m_s"), 0.5);
    // After release the mass accelerates downslope (towards -y) at most g (sin 32 - 0.2 cos 32).
    const auto pos = a.readDoubles("snapshots/position");
    double dy = 0.0;
    for (std::size_t i = 0; i < 250; ++i) dy += (pos[3 * 250 * 3 + 3 * i + 1] - pos[3 * i + 1]) / 250.0;
    EXPECT_LT(dy, -0.5);
    EXPECT_GT(dy, -0.5 * 9.81 * 1.5 * 1.5);
    const auto summary = nlohmann::json::parse(readFile(site.root / "simA" / "summary.json"));
    for (const char* k : {"peak_speed_m_s", "peak_speed_time_s", "part_stop_time_s", "bonds_broken_fraction_20s",
                          "particles_lost", "wall_time_s"})
        EXPECT_TRUE(summary.contains(k)) << k;
    EXPECT_EQ(summary["particles_lost"].get<int>(), 0);
    EXPECT_GT(summary["peak_speed_m_s"].get<double>(), 0.5);
    fs::remove_all(site.root);
}

namespace {

// Runs simulate with `overrides` on the site and returns the error it raised ("" if none).
std::string simulateError(const Site& site, const nlohmann::json& overrides) {
    auto inputs = site.dirs;
    inputs["source"] = site.root / "source";
    SimulateStage sim;
    nlohmann::json o = {{"release_times_s", {0.0, 0.3, 0.6}}, {"end_time_s", 1.0}, {"snapshot_interval_s", 0.5}};
    for (auto& [k, v] : overrides.items()) o[k] = v;
    fs::remove_all(site.root / "scratch_guard");
    try {
        runStage(sim, defaults(sim, o), site.root / "sim_guard", site.root / "scratch_guard", inputs);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

}  // namespace

// Absurd micro-parameters are refused with the options to fix, instead of running for ever
// (density 1e-6 kg/m^3: a 4e-9 s timestep; stiffness 1e30 N/m) or returning success with every
// particle lost (stiffness 1e-3 N/m).
TEST(BondsStages, GuardRailsRefuseAbsurdRuns) {
    Site site = makeSite(::testing::UnitTest::GetInstance()->current_test_info()->name());
    SourceStage source;
    runStage(source, defaults(source, {{"particle_count", 250}, {"monitors", {2, 2, 3}}}), site.root / "source",
             site.root / "scratch_source", site.dirs);

    // Too many steps: refused before settling, naming the estimate and the options.
    for (const nlohmann::json& bad : {nlohmann::json{{"density", 1e-6}},
                                      nlohmann::json{{"contact_normal_stiffness_n_per_m", 1e30}},
                                      nlohmann::json{{"max_steps", 1000}}}) {
        const std::string what = simulateError(site, bad);
        EXPECT_NE(what.find("simulate.max_steps"), std::string::npos) << bad.dump() << ": " << what;
        EXPECT_NE(what.find("simulate.density"), std::string::npos) << what;
        EXPECT_NE(what.find("simulate.contact_normal_stiffness_n_per_m"), std::string::npos) << what;
        EXPECT_NE(what.find("steps"), std::string::npos) << what;
    }
    // Soft contacts: settling sinks the spheres through the walls.
    {
        const std::string what = simulateError(site, {{"contact_normal_stiffness_n_per_m", 1e-3},
                                                      {"contact_shear_stiffness_n_per_m", 1e-3}});
        EXPECT_NE(what.find("settling"), std::string::npos) << what;
        EXPECT_NE(what.find("simulate.contact_normal_stiffness_n_per_m"), std::string::npos) << what;
    }
    // Soft contacts without settling, part I thrown down at 100 m/s: it falls through the
    // terrain and leaves the simulation box; a third of the particles lost fails the run.
    {
        const std::string what = simulateError(site, {{"contact_normal_stiffness_n_per_m", 1e-3},
                                                      {"contact_shear_stiffness_n_per_m", 1e-3},
                                                      {"settle_steps", 0},
                                                      {"end_time_s", 4.0},
                                                      {"release_times_s", {0.0, 3.9, 3.9}},
                                                      {"initial_velocities", {{0.0, 0.0, -100.0}, {0.0, 0.0, 0.0}, {0.0, 0.0, 0.0}}}});
        EXPECT_NE(what.find("left the simulation box"), std::string::npos) << what;
        EXPECT_NE(what.find("simulate.max_lost_fraction"), std::string::npos) << what;
    }
    // The defaults still run (the guard rails do not trip on a sane run).
    EXPECT_EQ(simulateError(site, {}), "");
    fs::remove_all(site.root);
}

// The engine names its own fields; the stage maps them to config keys that exist.
TEST(BondsStages, EngineFieldsMapToConfigKeys) {
    EXPECT_EQ(SimulateStage::configKey("timestep_safety"), "simulate.timestep_safety");
    EXPECT_EQ(SimulateStage::configKey("particles.density"), "simulate.density");
    EXPECT_EQ(SimulateStage::configKey("contact_law.normal_stiffness_n_per_m"),
              "simulate.contact_normal_stiffness_n_per_m");
    OptionSet set;
    SimulateStage().declareOptions(set);
    for (const char* f : {"timestep_safety", "particles.density", "contact_law.normal_stiffness_n_per_m",
                          "contact_law.shear_stiffness_n_per_m", "contact_law.restitution",
                          "contact_law.rolling_friction", "normalStiffness", "maxLostFraction", "maxSettleMoveRadii"}) {
        const std::string key = SimulateStage::configKey(f);
        ASSERT_EQ(key.rfind("simulate.", 0), 0u) << f << " -> " << key;
        bool declared = false;
        for (const auto& spec : set.specs()) declared |= "simulate." + spec.key() == key;
        EXPECT_TRUE(declared) << f << " -> " << key << " is not an option of simulate";
    }
}

// Any number of parts (issue 19): four parts named and released by the site (the fourth after
// the end, so held throughout), and one part with a velocity from the config. Per-part counts
// and monitors, each part held until its release and given its velocity then, and the parts'
// stop times under their names.
TEST(PartsStages, FourPartsReleasedInTurnAsTheSiteSays) {
    const std::vector<TestPart> four = {{"A", 0.0, {0.0, 0.0, 0.0}, 1},
                                        {"B", 0.2, {0.0, -1.0, -2.0}, 2},
                                        {"C", 0.4, {0.0, 0.0, 0.0}, 1},
                                        {"D", 1.5, {0.0, 0.0, 0.0}, 2}};
    Site site = makeSite(::testing::UnitTest::GetInstance()->current_test_info()->name(), four);
    SourceStage source;
    runStage(source, defaults(source, {{"particle_count", 250}}), site.root / "source", site.root / "scratch_source",
             site.dirs);
    const auto packed = nlohmann::json::parse(readFile(site.root / "source" / "source.json"));
    const auto perPart = packed["particles_per_part"].get<std::vector<int>>();
    ASSERT_EQ(perPart.size(), 4u);
    Hdf5File src(site.root / "source" / "source.h5", Hdf5File::Mode::ReadOnly);
    const auto part = src.readInts("particles/part");
    const auto monitor = src.readInts("particles/monitor");
    std::vector<int> counted(4, 0), monitors(4, 0);
    for (std::size_t i = 0; i < part.size(); ++i) {
        ASSERT_GE(part[i], 1);
        ASSERT_LE(part[i], 4);
        ++counted[static_cast<std::size_t>(part[i]) - 1];
        if (monitor[i] > 0) ++monitors[static_cast<std::size_t>(part[i]) - 1];
    }
    EXPECT_EQ(counted, perPart);
    for (int c : counted) EXPECT_GT(c, 20);
    EXPECT_EQ(monitors, (std::vector<int>{1, 2, 1, 2}));  // the site's, source.monitors null

    auto inputs = site.dirs;
    inputs["source"] = site.root / "source";
    SimulateStage sim;
    runStage(sim,
             defaults(sim, {{"end_time_s", 1.0}, {"snapshot_interval_s", 0.5}, {"stop_kinetic_fraction", 0.0}}),
             site.root / "sim", site.root / "scratch_sim", inputs);
    Hdf5File h(site.root / "sim" / "simulation.h5", Hdf5File::Mode::ReadOnly);
    EXPECT_EQ(h.readDoubles("parts/release_time"), (std::vector<double>{0.0, 0.2, 0.4, 1.5}));
    const auto time = h.readDoubles("series/time");
    const std::size_t T = time.size();
    ASSERT_EQ(T, 11u);
    EXPECT_EQ(h.dims("series/part_speed_p95"), (std::vector<std::uint64_t>{T, 4}));
    EXPECT_EQ(h.dims("series/broken_bonds_by_part"), (std::vector<std::uint64_t>{T, 4}));
    EXPECT_EQ(h.dims("parts/stop_time"), (std::vector<std::uint64_t>{4}));
    const auto p95 = h.readDoubles("series/part_speed_p95");
    for (std::size_t k = 0; k < T; ++k)
        for (std::size_t p = 0; p < 4; ++p)
            if (time[k] < four[p].releaseTime - 1e-9)  // held fixed: not moving
                EXPECT_EQ(p95[k * 4 + p], 0.0) << "part " << p + 1 << " at t = " << time[k];
    // Released at the sample at 0.2 s (the first step at or after it) with the site's velocity (0, -1, -2) m/s: every particle
    // of part B has its speed sqrt(5) there, before any step.
    ASSERT_LT(time[1], 0.2);
    ASSERT_GE(time[2], 0.2);
    EXPECT_DOUBLE_EQ(p95[2 * 4 + 1], std::sqrt(5.0));
    // A and C move after their release; D never is released.
    EXPECT_GT(p95[(T - 1) * 4 + 0], 0.1);
    EXPECT_GT(p95[(T - 1) * 4 + 2], 0.01);
    const auto pos = h.readDoubles("snapshots/position");
    const std::size_t n = part.size(), S = h.readDoubles("snapshots/time").size();
    for (std::size_t i = 0; i < n; ++i)
        if (part[i] == 4)
            for (int d = 0; d < 3; ++d) ASSERT_EQ(pos[(S - 1) * n * 3 + i * 3 + d], pos[i * 3 + d]) << i;
    const auto monitorPart = h.readInts("monitors/part");
    EXPECT_EQ(std::count(monitorPart.begin(), monitorPart.end(), 2), 2);
    EXPECT_EQ(std::count(monitorPart.begin(), monitorPart.end(), 4), 2);
    // The stop times under the site's names; D never moved: null.
    const auto summary = nlohmann::json::parse(readFile(site.root / "sim" / "summary.json"));
    const auto& stops = summary["part_stop_time_s"];
    ASSERT_EQ(stops.size(), 4u);
    for (const char* name : {"A", "B", "C", "D"}) EXPECT_TRUE(stops.contains(name)) << stops.dump();
    EXPECT_TRUE(stops["D"].is_null());

    // A list for another count of parts is refused before the run, naming the key and the count.
    const std::string what = simulateError(site, {{"release_times_s", {0.0, 0.3, 0.6}}});
    EXPECT_NE(what.find("simulate.release_times_s"), std::string::npos) << what;
    EXPECT_NE(what.find("the site has 4 part(s)"), std::string::npos) << what;
    const std::string velocities = simulateError(site, {{"release_times_s", {0.0, 0.3, 0.6, 0.9}},
                                                        {"initial_velocities", {{0.0, 0.0, 0.0}}}});
    EXPECT_NE(velocities.find("simulate.initial_velocities"), std::string::npos) << velocities;
    fs::remove_all(site.root);
}

TEST(PartsStages, OnePartWithTheConfigsVelocity) {
    Site site = makeSite(::testing::UnitTest::GetInstance()->current_test_info()->name(), {{"1", 0.0, {}, 3}});
    SourceStage source;
    runStage(source, defaults(source, {{"particle_count", 250}}), site.root / "source", site.root / "scratch_source",
             site.dirs);
    const auto packed = nlohmann::json::parse(readFile(site.root / "source" / "source.json"));
    EXPECT_EQ(packed["particles_per_part"].get<std::vector<int>>(), (std::vector<int>{250}));
    auto inputs = site.dirs;
    inputs["source"] = site.root / "source";
    SimulateStage sim;
    // Paper frame X/Y/Z with +Y at 320 deg: (0, 0, -1.5) is straight down whatever the azimuth.
    runStage(sim,
             defaults(sim, {{"end_time_s", 0.3}, {"snapshot_interval_s", 0.3}, {"stop_kinetic_fraction", 0.0},
                            {"initial_velocities", {{0.0, 0.0, -1.5}}}}),
             site.root / "sim", site.root / "scratch_sim", inputs);
    Hdf5File h(site.root / "sim" / "simulation.h5", Hdf5File::Mode::ReadOnly);
    EXPECT_EQ(h.readDoubles("parts/release_time"), (std::vector<double>{0.0}));
    const auto p95 = h.readDoubles("series/part_speed_p95");
    ASSERT_EQ(p95.size(), h.readDoubles("series/time").size());
    EXPECT_DOUBLE_EQ(p95[0], 1.5);
    EXPECT_EQ(h.readInts("monitors/part"), (std::vector<std::int32_t>{1, 1, 1}));
    const auto summary = nlohmann::json::parse(readFile(site.root / "sim" / "summary.json"));
    EXPECT_EQ(summary["part_stop_time_s"].size(), 1u);
    EXPECT_TRUE(summary["part_stop_time_s"].contains("1")) << summary["part_stop_time_s"].dump();
    fs::remove_all(site.root);
}
