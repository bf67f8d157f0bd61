// The whole chain terrain.site (chute) -> terrain.ingest -> terrain.mesh -> source -> simulate ->
// analyse through the make-style Runner: the analyse stage on a real (tiny) simulation. Checks
// what must hold whatever the dynamics: the deposit holds the particles' volume, every contract
// file is written, and the run-out lies on the chute.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/Runner.hpp"
#include "stages/AnalyseStage.hpp"
#include "stages/SimulateStage.hpp"
#include "stages/SourceStage.hpp"
#include "stages/TerrainIngestStage.hpp"
#include "stages/TerrainMeshStage.hpp"
#include "stages/TerrainSiteStage.hpp"

using namespace rockslide;
namespace fs = std::filesystem;

namespace {

Registry chainRegistry() {
    Registry r;
    r.add(std::make_unique<TerrainSiteStage>());
    r.add(std::make_unique<TerrainIngestStage>());
    r.add(std::make_unique<TerrainMeshStage>());
    r.add(std::make_unique<SourceStage>());
    r.add(std::make_unique<SimulateStage>());
    r.add(std::make_unique<AnalyseStage>());
    return r;
}

const char* kConfig = R"(run: chute
stages: [terrain.site, terrain.ingest, terrain.mesh, source, simulate, analyse]
terrain:
  site: {kind: chute}
  ingest: {dem: site}
  mesh: {target_triangles: 2000}
source: {particle_count: 300, monitors: [3, 3, 3]}
simulate:
  end_time_s: 2
  release_times_s: [0, 0.5, 1.0]
  contact_normal_stiffness_n_per_m: 2.0e9
  contact_shear_stiffness_n_per_m: 2.0e9
  snapshot_interval_s: 0.5
)";

}  // namespace

TEST(AnalyseChutePipeline, DepositHoldsTheParticlesOfARealSimulation) {
    const fs::path dir = fs::temp_directory_path() / "rockslide_analyse_chute";
    fs::create_directories(dir);
    std::ofstream(dir / "chute.yaml") << "output_dir: " << (dir / "out").string() << "\n"
                                      << kConfig;
    const Registry reg = chainRegistry();
    RunRequest req;
    req.configFile = dir / "chute.yaml";
    const RunReport rep = Runner(reg).run(req);
    const fs::path a = rep.runDir / "analyse";
    const nlohmann::json m = nlohmann::json::parse(readFile(a / "metrics.json"));
    // Volume: every particle on the grid, the deposit = solid volume / (1 - porosity).
    EXPECT_EQ(m["particles_off_grid"].get<int>(), 0);
    EXPECT_NEAR(m["deposit_solid_volume_m3"].get<double>(),
                m["particles_solid_volume_m3"].get<double>(),
                1e-6 * m["particles_solid_volume_m3"].get<double>());
    // The chute: source top at x_local 690, 90 m long; the path ends at x_local 100.
    // After 2 s the mass has barely started: the toe is still on the chute, below the crown.
    const double runout = m["runout_m"].get<double>();
    EXPECT_GT(runout, 0.0);
    EXPECT_LT(runout, 700.0);
    EXPECT_GT(m["fall_height_m"].get<double>(), 0.0);
    EXPECT_GT(m["peak_speed_m_s"].get<double>(), 1.0);
    for (const char* f :
         {"deposit_thickness.tif", "post_event_dem.tif", "max_velocity.tif", "max_thickness.tif",
          "deposit_outline.geojson", "profiles.csv", "profiles.h5", "velocity_fields.h5"})
        EXPECT_TRUE(fs::exists(a / f)) << f;
    std::cout << "chute run-out " << runout << " m, fall height " << m["fall_height_m"]
              << " m, path run-out " << m["path_runout_m"] << " m, peak speed "
              << m["peak_speed_m_s"] << " m/s, duration " << m["duration_s"] << " s\n";
    fs::remove_all(dir);
}
