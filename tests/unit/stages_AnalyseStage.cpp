// The analyse stage on tiny upstream outputs written here (a tilted-plane DEM, a square source,
// 100 spheres that move from the source to a known deposit): the files of CONTRACTS.md come out,
// read back with the right numbers, and a given observation yields comparison.json.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Config.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Hdf5File.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/StageContext.hpp"
#include "run/SimulationFile.hpp"
#include "stages/AnalyseStage.hpp"
#include "terrain/RasterIo.hpp"
#include "tests/support/Scratch.hpp"

using namespace rockslide;
namespace fs = std::filesystem;

namespace {

const double kWest = 400000, kSouth = 3490000, kCell = 30;

class AnalyseStageTest : public ::testing::Test {
  protected:
    void SetUp() override {
        m_root = fs::temp_directory_path() / ("rockslide_analyse_" + std::to_string(::getpid()));
        fs::remove_all(m_root);
        for (const char* d :
             {"terrain.ingest", "terrain.site", "source", "simulate", "out", "scratch"})
            fs::create_directories(m_root / d);
        Raster dem(40, 20, kWest, kSouth + 20 * kCell, kCell);
        dem.setEpsg(32648);
        dem.setCrsWkt(wktFromEpsg(32648));
        for (int r = 0; r < 20; ++r)
            for (int c = 0; c < 40; ++c) dem.at(c, r) = 2000 - 0.3 * (dem.cellCenterX(c) - kWest);
        writeGeoTiff(dem, m_root / "terrain.ingest/dem.tif");
        Raster src = dem.likeThis(0.0);
        for (int r = 8; r <= 11; ++r)
            for (int c = 2; c <= 5; ++c) src.at(c, r) = 10.0;
        writeGeoTiff(src, m_root / "terrain.site/source_thickness.tif");
        const nlohmann::json site = {
            {"kind", "test"},
            {"epsg", 32648},
            {"crown", {kWest + 60, kSouth + 300, 1990.0}},
            {"path", {{kWest + 60, kSouth + 300}, {kWest + 1190, kSouth + 300}}},
            {"profiles",
             {{{"name", "I-I'"},
               {"from", {kWest + 945, kSouth + 10}},
               {"to", {kWest + 945, kSouth + 590}}},
              {{"name", "II-II'"},
               {"from", {kWest + 100, kSouth + 10}},
               {"to", {kWest + 100, kSouth + 590}}}}}};
        writeFileAtomic(m_root / "terrain.site/site.json", site.dump());
        {
            Hdf5File h(m_root / "source/source.h5", Hdf5File::Mode::Create);
            h.setAttribute("/", "porosity", 1 - std::numbers::pi / 6);
        }
        // simulation.h5 through its one writer (run/SimulationFile.hpp).
        SimulationFile sim;
        sim.originX = kWest;
        sim.originY = kSouth;
        sim.epsg = 32648;
        const int n = 100;
        sim.radius.assign(n, 3.0);
        sim.part.assign(n, 1);
        for (int s = 0; s < 2; ++s)
            for (int j = 0; j < 10; ++j)
                for (int i = 0; i < 10; ++i) {
                    const double x0 = s == 0 ? 90.0 : 900.0;
                    sim.snapshotPosition.insert(sim.snapshotPosition.end(), {x0 + 3 + 6 * i, 270.0 + 3 + 6 * j, 1800.0});
                    sim.snapshotVelocity.insert(sim.snapshotVelocity.end(), {s == 0 ? 30.0 : 0.0, s == 0 ? 40.0 : 0.0, 0.0});
                }
        sim.snapshotTime = {0.0, 10.0};
        for (int k = 0; k <= 100; ++k) {
            sim.seriesTime.push_back(0.1 * k);
            sim.partSpeedP95.push_back(k < 50 ? 45.0 : 0.0);  // one part (every particle's part is 1)
            sim.maxSpeed.push_back(k < 50 ? 50.0 : 0.0);
            sim.meanSpeed.push_back(k < 50 ? 40.0 : 0.0);
            sim.frontPosition.push_back(9.0 * k);
            sim.brokenBonds.push_back(0.0);
            sim.brokenBondsByPart.push_back(0.0);
            for (auto* mv : {&sim.monitorVelocity, &sim.monitorVelocityPaper})
                mv->insert(mv->end(), {k < 50 ? 30.0 : 0.0, k < 50 ? 40.0 : 0.0, 0.0});
        }
        sim.monitorIds = {0};
        sim.monitorPart = {1};
        sim.partReleaseTime = {0.0};
        sim.partStopTime = {5.0};
        sim.stopSpeed = 0.5;
        writeSimulationFile(m_root / "simulate/simulation.h5", sim, Provenance{});
    }
    void TearDown() override { fs::remove_all(m_root); }

    Options options(const nlohmann::json& overrides = nlohmann::json::object()) const {
        OptionSet set;
        AnalyseStage().declareOptions(set);
        nlohmann::json v = nlohmann::json::object();
        for (const auto& s : set.specs())
            v[s.key()] = s.defaultJson() ? *s.defaultJson() : nlohmann::json(nullptr);
        for (auto it = overrides.begin(); it != overrides.end(); ++it) v[it.key()] = it.value();
        return Options("analyse", v);
    }

    void run(const Options& o) {
        Provenance prov;
        prov.stage = "analyse";
        prov.stageKey = "test";
        StageContext ctx(o, m_root / "out",
                         {{"simulate", m_root / "simulate"},
                          {"source", m_root / "source"},
                          {"terrain.ingest", m_root / "terrain.ingest"},
                          {"terrain.site", m_root / "terrain.site"}},
                         m_root / "scratch", prov, 1);
        AnalyseStage().run(ctx);
        m_summary = ctx.summary();
    }

    fs::path m_root;
    nlohmann::json m_summary;
};

}  // namespace

TEST_F(AnalyseStageTest, WritesTheContractFilesWithTheRightNumbers) {
    run(options());
    const fs::path out = m_root / "out";
    for (const char* f :
         {"deposit_thickness.tif", "post_event_dem.tif", "max_velocity.tif", "max_thickness.tif",
          "deposit_outline.geojson", "metrics.json", "profiles.csv", "profiles.h5",
          "velocity_fields.h5", "pre_event_surface.tif"})
        EXPECT_TRUE(fs::exists(out / f)) << f;
    EXPECT_FALSE(fs::exists(out / "comparison.json"));

    const Raster t = readRaster(out / "deposit_thickness.tif");
    double volume = 0;
    for (double v : t.data()) volume += v * kCell * kCell;
    EXPECT_NEAR(volume, 6.0 * 60 * 60, 1e-2);  // Float32 on disk
    EXPECT_EQ(t.epsg(), 32648);
    const Raster post = readRaster(out / "post_event_dem.tif");
    EXPECT_NEAR(post.at(30, 9), 2000 - 0.3 * 915 + 6.0, 1e-3);
    EXPECT_NEAR(readRaster(out / "max_velocity.tif").at(3, 9), 50.0, 1e-4);

    const nlohmann::json m = nlohmann::json::parse(readFile(out / "metrics.json"));
    EXPECT_NEAR(m["runout_m"].get<double>(), std::hypot(945.0 - 60.0, 15.0), 1e-6);
    EXPECT_NEAR(m["fall_height_m"].get<double>(), 1990.0 - (2000 - 0.3 * 945.0), 1e-3);
    EXPECT_NEAR(m["path_runout_m"].get<double>(), 885.0, 1e-6);
    // No "field_toe" in this site.json: the toe is the path's last vertex.
    EXPECT_NEAR(m["path_field_toe_chainage_m"].get<double>(), 1130.0, 1e-6);
    EXPECT_NEAR(m["duration_s"].get<double>(), 5.0, 1e-9);
    EXPECT_NEAR(m["motion"]["parts"]["I"]["stop_time_s"].get<double>(), 5.0, 1e-9);
    EXPECT_NEAR(m["motion"]["max_front_position_m"].get<double>(), 900.0, 1e-9);
    EXPECT_TRUE(m.contains("provenance"));
    EXPECT_NEAR(m_summary["runout_m"].get<double>(), m["runout_m"].get<double>(), 1e-9);

    const nlohmann::json outline = nlohmann::json::parse(readFile(out / "deposit_outline.geojson"));
    ASSERT_EQ(outline["features"].size(), 1u);
    EXPECT_NEAR(outline["features"][0]["properties"]["area_m2"].get<double>(), 3600.0, 1e-6);

    const Hdf5File prof(out / "profiles.h5", Hdf5File::Mode::ReadOnly);
    EXPECT_EQ(prof.stringAttribute("/profiles/01", "name"), "I-I'");
    EXPECT_EQ(prof.stringAttribute("/profiles/02", "name"), "II-II'");
    const Hdf5File vf(out / "velocity_fields.h5", Hdf5File::Mode::ReadOnly);
    EXPECT_EQ(vf.dims("/grid/speed"), (std::vector<std::uint64_t>{2, 20, 40}));
    EXPECT_EQ(vf.dims("/particles/speed"), (std::vector<std::uint64_t>{2, 100}));
}

TEST_F(AnalyseStageTest, ComparesWithAnObservedRasterAndOutline) {
    // The observation is the simulated deposit itself: a perfect score, zero residual.
    const Raster dep = [&] {
        run(options());
        return readRaster(m_root / "out/deposit_thickness.tif");
    }();
    writeGeoTiff(dep, m_root / "observed.tif");
    fs::remove_all(m_root / "out");
    fs::create_directories(m_root / "out");
    run(options({{"observation", (m_root / "observed.tif").string()}}));
    const nlohmann::json c = nlohmann::json::parse(readFile(m_root / "out/comparison.json"));

    EXPECT_DOUBLE_EQ(c["csi"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(c["hss"].get<double>(), 1.0);
    EXPECT_DOUBLE_EQ(c["excess_travel_distance_ratio"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(c["spi"].get<double>(), 1.0);
    EXPECT_NEAR(c["residual_rms_m"].get<double>(), 0.0, 1e-6);
    EXPECT_TRUE(fs::exists(m_root / "out/residual_thickness.tif"));
    // The TP/FP/FN map: every deposit cell a true positive, no other class.
    const Raster classes = readRaster(m_root / "out/confusion_classes.tif");
    int tp = 0, other = 0;
    for (double v : classes.data()) {
        if (v == 1) ++tp;
        else if (v != 0) ++other;
    }
    EXPECT_EQ(tp, c["true_positive_cells"].get<double>());
    EXPECT_GT(tp, 0);
    EXPECT_EQ(other, 0);

    // An outline one cell east of the deposit, with r.avaflow's 5x observed-area domain.
    const nlohmann::json gj = {{"type", "Polygon"},
                               {"coordinates",
                                {{{kWest + 930, kSouth + 270},
                                  {kWest + 990, kSouth + 270},
                                  {kWest + 990, kSouth + 330},
                                  {kWest + 930, kSouth + 330},
                                  {kWest + 930, kSouth + 270}}}}};
    writeFileAtomic(m_root / "observed.geojson", gj.dump());
    fs::remove_all(m_root / "out");
    fs::create_directories(m_root / "out");
    run(options({{"observation", (m_root / "observed.geojson").string()},
                 {"negative_domain", "multiple_of_observed"}}));
    const nlohmann::json o = nlohmann::json::parse(readFile(m_root / "out/comparison.json"));

    EXPECT_EQ(o["true_positive_cells"].get<double>(), 2);
    EXPECT_EQ(o["true_negative_cells"].get<double>(), 18);
    EXPECT_NEAR(o["csi"].get<double>(), 2.0 / 6.0, 1e-12);
    // Farthest observed cell centre x_local 975, simulated 945 (crown at x 60, y 300; rows at y
    // 285/315).
    EXPECT_NEAR(o["excess_travel_distance_ratio"].get<double>(),
                std::hypot(885.0, 15.0) / std::hypot(915.0, 15.0) - 1.0, 1e-12);
    EXPECT_FALSE(fs::exists(m_root / "out/residual_thickness.tif"));
    // 2 TP, 2 FN (the outline's cells east of the deposit) and the FP cells in the map.
    const Raster oc = readRaster(m_root / "out/confusion_classes.tif");
    int n[4] = {0, 0, 0, 0};
    for (double v : oc.data())
        if (v >= 0 && v <= 3) ++n[static_cast<int>(v)];
    EXPECT_EQ(n[1], 2);
    EXPECT_EQ(n[2], o["false_positive_cells"].get<double>());
    EXPECT_EQ(n[3], o["false_negative_cells"].get<double>());
}

// The stage's declared options through the real config loader: defaults resolve, bad values and
// unknown keys fail with the key named.
namespace {
class Upstream : public Stage {
  public:
    explicit Upstream(std::string n) : m_name(std::move(n)) {}
    std::string name() const override { return m_name; }
    std::string summary() const override { return "faux upstream"; }
    void declareOptions(OptionSet&) const override {}
    std::vector<std::string> inputs(const Options&) const override { return {}; }
    void run(StageContext&) const override {}

  private:
    std::string m_name;
};

Registry analyseRegistry() {
    Registry r;
    for (const char* n : {"terrain.site", "terrain.ingest", "source", "simulate"})
        r.add(std::make_unique<Upstream>(n));
    r.add(std::make_unique<AnalyseStage>());
    return r;
}

std::string loadError(const std::string& analyseSection) {
    const Registry reg = analyseRegistry();
    try {
        loadConfigText(
            "stages: [terrain.site, terrain.ingest, source, simulate, analyse]\n" + analyseSection,
            "test.yaml", fs::temp_directory_path(), reg);
    } catch (const ConfigError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(AnalyseStageOptions, DefaultsResolveAndBadValuesNameTheKey) {
    const Registry reg = analyseRegistry();
    const ResolvedConfig c = loadConfigText(
        "stages: [terrain.site, terrain.ingest, source, simulate, analyse]\nanalyse:\n  "
        "toe_thickness_m: 2\n",
        "test.yaml", fs::temp_directory_path(), reg);
    const Options& o = c.options.at("analyse");
    EXPECT_DOUBLE_EQ(o.number("toe_thickness_m"), 2.0);
    EXPECT_DOUBLE_EQ(o.number("negative_domain_multiple"), 5.0);
    EXPECT_TRUE(o.isNull("observation"));
    EXPECT_TRUE(o.isNull("profiles"));
    EXPECT_EQ(o.numbers("runout_quantiles").size(), 4u);
    EXPECT_EQ(loadError(""), "");
    EXPECT_NE(loadError("analyse:\n  negative_domain: five\n").find("negative_domain"),
              std::string::npos);
    EXPECT_NE(loadError("analyse:\n  toe_thikness_m: 1\n").find("toe_thikness_m"),
              std::string::npos);
    EXPECT_NE(loadError("analyse:\n  toe_thickness_m: -1\n").find("toe_thickness_m"),
              std::string::npos);
    EXPECT_NE(loadError("analyse:\n  observation: /no/such/file.tif\n").find("observation"),
              std::string::npos);
    EXPECT_NE(loadError("analyse:\n  runout_quantiles: [0.5, 1.5]\n").find("runout_quantiles"),
              std::string::npos);
    EXPECT_NE(loadError("analyse:\n  profiles: [{name: a, from: [0, 0]}]\n").find("profiles"),
              std::string::npos);
}

TEST_F(AnalyseStageTest, AnObservationFolderGivesTheScoresAndEachScalarAgainstTheRun) {
    const Raster dep = [&] {
        run(options());
        return readRaster(m_root / "out/deposit_thickness.tif");
    }();
    const nlohmann::json m0 = nlohmann::json::parse(readFile(m_root / "out/metrics.json"));
    const double runout = m0["path_runout_m"].get<double>(), volume = m0["deposit_volume_m3"].get<double>();
    // The simulated deposit itself, a source scar of -4 m (erosion, not deposit) and scalars.
    Raster observed = dep;
    observed.at(3, 9) = -4.0;
    const fs::path obs = m_root / "obs";
    fs::create_directories(obs);
    writeGeoTiff(observed, obs / "deposit_thickness.tif");
    writeFileAtomic(obs / "observation.yaml",
                    "runout_m: 1000\nrunout_m_sigma: 40\ndeposit_volume_m3: 50000\nduration_s: 7\n"
                    "mass_beyond: [{chainage_m: 500, fraction_at_least: 0.9}, {chainage_m: 870, fraction_at_least: 0.9}]\n");
    fs::remove_all(m_root / "out");
    fs::create_directories(m_root / "out");
    run(options({{"observation", obs.string()}}));
    const nlohmann::json c = nlohmann::json::parse(readFile(m_root / "out/comparison.json"));
    EXPECT_DOUBLE_EQ(c["csi"].get<double>(), 1.0);
    EXPECT_NEAR(c["residual_rms_m"].get<double>(), 0.0, 1e-6);
    // The scar is erosion, not a negative deposit: the observed volume is the simulated one.
    EXPECT_NEAR(c["observed_volume_m3"].get<double>(), c["simulated_volume_m3"].get<double>(),
                1e-6 * c["simulated_volume_m3"].get<double>());
    EXPECT_TRUE(fs::exists(m_root / "out/residual_thickness.tif"));
    const auto& r = c["scalars"]["runout_m"];
    EXPECT_EQ(r["simulated_key"], "path_runout_m");
    EXPECT_DOUBLE_EQ(r["simulated_value"].get<double>(), runout);
    EXPECT_DOUBLE_EQ(r["difference"].get<double>(), runout - 1000);
    EXPECT_DOUBLE_EQ(r["z_score"].get<double>(), (runout - 1000) / 40);
    const auto& v = c["scalars"]["deposit_volume_m3"];
    EXPECT_DOUBLE_EQ(v["difference"].get<double>(), volume - 50000);
    EXPECT_TRUE(v["z_score"].is_null());
    EXPECT_TRUE(v["observed_sigma"].is_null());
    EXPECT_FALSE(c["scalars"].contains("fall_height_m"));
    EXPECT_EQ(c["scalars"]["duration_s"]["simulated_key"], "duration_s");
    const nlohmann::json m = nlohmann::json::parse(readFile(m_root / "out/metrics.json"));
    EXPECT_EQ(m["comparison"]["scalars"], c["scalars"]);
    EXPECT_DOUBLE_EQ(m["comparison"]["csi"].get<double>(), 1.0);
    // Along the path (due east from the crown at x 60): the observation is the run, so the earth
    // mover's distance is 0 and the fronts agree; the fractions beyond 500 m and 870 m by hand
    // from the deposit raster's cell centres.
    EXPECT_DOUBLE_EQ(c["along_path"]["earth_movers_distance_m"].get<double>(), 0.0);
    EXPECT_DOUBLE_EQ(c["along_path"]["observed_front_m"].get<double>(), c["along_path"]["simulated_front_m"].get<double>());
    double total = 0, beyond870 = 0;
    for (int row = 0; row < dep.rows(); ++row)
        for (int col = 0; col < dep.cols(); ++col) {
            const double h = dep.at(col, row);
            if (!(h > 0)) continue;
            total += h;
            if (dep.cellCenterX(col) - (kWest + 60) > 870) beyond870 += h;
        }
    ASSERT_GT(beyond870, 0);
    ASSERT_LT(beyond870 / total, 0.9);
    ASSERT_EQ(c["mass_beyond"].size(), 2u);
    EXPECT_NEAR(c["mass_beyond"][0]["simulated_fraction"].get<double>(), 1.0, 1e-12);
    EXPECT_TRUE(c["mass_beyond"][0]["satisfied"].get<bool>());
    EXPECT_NEAR(c["mass_beyond"][1]["simulated_fraction"].get<double>(), beyond870 / total, 1e-6);
    EXPECT_NEAR(c["mass_beyond"][1]["observed_fraction"].get<double>(), beyond870 / total, 1e-6);
    EXPECT_FALSE(c["mass_beyond"][1]["satisfied"].get<bool>());
    EXPECT_EQ(m["comparison"]["mass_beyond"], c["mass_beyond"]);

    // Scalars alone: no map to score, only the scalars.
    fs::remove(obs / "deposit_thickness.tif");
    fs::remove_all(m_root / "out");
    fs::create_directories(m_root / "out");
    run(options({{"observation", obs.string()}}));
    const nlohmann::json s = nlohmann::json::parse(readFile(m_root / "out/comparison.json"));
    EXPECT_FALSE(s.contains("csi"));
    EXPECT_DOUBLE_EQ(s["scalars"]["runout_m"]["difference"].get<double>(), runout - 1000);
    EXPECT_FALSE(fs::exists(m_root / "out/residual_thickness.tif"));
    const nlohmann::json ms = nlohmann::json::parse(readFile(m_root / "out/metrics.json"));
    EXPECT_FALSE(ms["comparison"].contains("csi"));
    EXPECT_TRUE(ms["comparison"].contains("scalars"));
    EXPECT_EQ(AnalyseStage().externalFiles(options({{"observation", obs.string()}})),
              (std::vector<fs::path>{obs / "observation.yaml"}));
}

TEST(AnalyseStageOptions, ABadObservationFolderFailsAtValidation) {
    const fs::path obs = rockslide::testing::freshScratchDir("analyse_obs");
    writeFileAtomic(obs / "observation.yaml", "runout_m: -3\n");
    const std::string e = loadError("analyse:\n  observation: " + obs.string() + "\n");
    EXPECT_NE(e.find("observation.yaml"), std::string::npos) << e;
    EXPECT_NE(e.find("runout_m"), std::string::npos) << e;
    EXPECT_NE(e.find("must be > 0"), std::string::npos) << e;
    fs::remove_all(obs);
}
