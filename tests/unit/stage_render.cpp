// The render stage end to end on a synthetic run: upstream folders (terrain.ingest, terrain.site,
// terrain.mesh, simulate, analyse) are written in code in the contract's formats (CONTRACTS.md),
// the stage runs, and every figure, the animation frames, the ParaView series and render.json
// must exist, be stamped with provenance and not be blank renders.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "../image/SyntheticScene.hpp"
#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Hdf5File.hpp"
#include "pipeline/OptionSpec.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/Runner.hpp"
#include "pipeline/StageContext.hpp"
#include "render/ImageCompare.hpp"
#include "render/PngFile.hpp"
#include "run/SimulationFile.hpp"
#include "stages/RenderStage.hpp"
#include "stages/StageList.hpp"
#include "terrain/MeshIo.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/TinMesher.hpp"
#include "tests/support/TestPaths.hpp"

namespace rockslide {
namespace {

namespace fs = std::filesystem;

constexpr double kOx = 500000.0, kOy = 3500000.0;  // the local frame's origin in EPSG:32648

Raster inCrs(const Raster& local) {
    Raster r(local.cols(), local.rows(), local.originX() + kOx, local.originY() + kOy,
             local.cellSize());
    r.data() = local.data();
    r.setEpsg(32648);
    return r;
}

struct Upstream {
    fs::path root;
    std::map<std::string, fs::path> dirs;
};

Upstream writeUpstream(const fs::path& root) {
    fs::remove_all(root);
    Upstream u{root, {}};
    for (const char* s :
         {"terrain.ingest", "terrain.site", "terrain.mesh", "simulate", "analyse"}) {
        u.dirs[s] = root / s;
        fs::create_directories(root / s);
    }
    writeGeoTiff(inCrs(synthetic::dem()), u.dirs["terrain.ingest"] / "dem.tif");
    GeoTiffOptions byte;
    byte.type = RasterType::Byte;
    byte.nodata = 255;
    writeGeoTiff(inCrs(synthetic::parts()), u.dirs["terrain.site"] / "source_parts.tif", byte);
    nlohmann::json site = {
        {"kind", "chute"}, {"epsg", 32648}, {"profiles", nlohmann::json::array()}};
    site["path"] = nlohmann::json::array();
    for (const auto& q : synthetic::path()) site["path"].push_back({q[0] + kOx, q[1] + kOy});
    for (const auto& p : synthetic::profiles())
        site["profiles"].push_back({{"name", p.name},
                                    {"from", {p.fromX + kOx, p.fromY + kOy}},
                                    {"to", {p.toX + kOx, p.toY + kOy}}});
    writeFileAtomic(u.dirs["terrain.site"] / "site.json", site.dump());

    const TriMesh mesh = synthetic::mesh();
    {  // mesh.h5 and simulation.h5 through their writers (terrain/MeshIo.hpp, run/SimulationFile.hpp)
        TinResult tin;
        tin.mesh = mesh;
        tin.originX = kOx;
        tin.originY = kOy;
        writeMeshHdf5(tin, u.dirs["terrain.mesh"] / "mesh.h5", {32648, {}});
    }
    {
        const auto p = synthetic::particles();
        const std::size_t n = p.part.size();
        SimulationFile sim;
        sim.originX = kOx;
        sim.originY = kOy;
        sim.epsg = 32648;
        sim.radius.assign(n, 3.0);
        sim.part.assign(p.part.begin(), p.part.end());
        for (double t = 0; t <= 60 + 1e-9; t += 5) {
            sim.snapshotTime.push_back(t);
            const auto f = synthetic::frameAt(p, t);
            for (std::size_t i = 0; i < n; ++i) {
                sim.snapshotPosition.insert(sim.snapshotPosition.end(), {f.position[i].x(), f.position[i].y(), f.position[i].z()});
                sim.snapshotVelocity.insert(sim.snapshotVelocity.end(), {f.velocity[i].x(), f.velocity[i].y(), f.velocity[i].z()});
            }
        }
        const auto m = synthetic::monitors();
        const auto b = synthetic::bonds();
        sim.seriesTime = m.time;
        sim.monitorVelocity = m.velocity;
        for (double t : m.time) {  // the speed series of the contract (figures do not draw them)
            double vmax = 0, vsum = 0;
            const auto f = synthetic::frameAt(p, t);
            for (const auto& v : f.velocity) {
                vmax = std::max(vmax, v.norm());
                vsum += v.norm();
            }
            sim.maxSpeed.push_back(vmax);
            sim.meanSpeed.push_back(vsum / double(f.velocity.size()));
        }
        // The paper's frame: +Y toward azimuth 320 deg, +X 90 deg clockwise from it.
        const double a = 320.0 * M_PI / 180.0;
        for (std::size_t i = 0; i < m.velocity.size(); i += 3) {
            const double vx = m.velocity[i], vy = m.velocity[i + 1];
            sim.monitorVelocityPaper.insert(sim.monitorVelocityPaper.end(), {vx * std::cos(a) - vy * std::sin(a),
                                                                             vx * std::sin(a) + vy * std::cos(a), m.velocity[i + 2]});
        }
        sim.frameYAzimuthDeg = 320.0;
        sim.monitorPart.assign(m.part.begin(), m.part.end());
        for (std::size_t k = 0; k < m.part.size(); ++k) sim.monitorIds.push_back(static_cast<std::int32_t>(k));
        sim.brokenBonds = b.broken;
        sim.brokenBondsByPart = b.brokenByPart;
        for (std::int32_t i = 0; i + 1 < std::int32_t(n); i += 2) {
            sim.bondPairs.insert(sim.bondPairs.end(), {i, i + 1});
            sim.bondBreakTime.push_back(i % 4 == 0 ? 12.0 : std::nan(""));
            sim.bondBreakMode.push_back(i % 4 == 0 ? 1 : 0);  // broken in tension, or intact
        }
        sim.partSpeedP95.assign(m.time.size() * 3, 0.0);
        writeSimulationFile(u.dirs["simulate"] / "simulation.h5", sim, Provenance{});
    }
    writeGeoTiff(inCrs(synthetic::thickness(1)), u.dirs["analyse"] / "deposit_thickness.tif");
    writeFileAtomic(u.dirs["analyse"] / "metrics.json",
                    R"({"runout_m": 612.4, "fall_height_m": 150.0})");
    {
        Hdf5File h(u.dirs["analyse"] / "profiles.h5", Hdf5File::Mode::Create);
        const auto panels = synthetic::profilePanels(1);
        for (std::size_t k = 0; k < panels.size(); ++k) {
            const std::string g = "/profiles/0" + std::to_string(k + 1);
            h.createGroup(g);
            h.setAttribute(g, "name", panels[k].name);
            h.write(g + "/distance", panels[k].distance, "m", "distance of each sample from the line's start");
            h.write(g + "/pre_event", panels[k].pre, "m", "pre-event surface elevation");
            h.write(g + "/post_event", panels[k].post[0], "m", "post-event surface elevation");
        }
    }
    return u;
}

Options renderOptions(nlohmann::json overrides) {
    RenderStage stage;
    OptionSet set;
    stage.declareOptions(set);
    nlohmann::json values = nlohmann::json::object();
    for (const auto& s : set.specs()) values[s.key()] = s.defaultJson().value_or(nullptr);
    for (auto& [k, v] : overrides.items()) values[k] = v;
    return Options("render", values);
}

TEST(RenderStage, RendersEveryFigureFromContractFiles) {
    const fs::path root = fs::path(ROCKSLIDE_BINARY_DIR) / "stage-render";
    const Upstream u = writeUpstream(root / "in");
    fs::remove_all(root / "out");
    fs::create_directories(root / "out");
    const Options opts = renderOptions({{"width_px", 800},
                                        {"height_px", 600},
                                        {"animation_width_px", 400},
                                        {"animation_stride", 3},
                                        {"paraview_stride", 2},
                                        {"variant_label", "friction 0.2"}});
    Provenance prov;
    prov.stage = "render";
    prov.stageKey = "testkey";
    StageContext ctx(opts, root / "out", u.dirs, root / "scratch", prov, 1);
    RenderStage().run(ctx);

    for (const char* f : {"fig05_source_parts.png", "fig06_deposit_map.png", "fig06_deposit_3d.png",
                          "fig07_profiles.png", "fig12_positions.png", "fig13_velocity.png",
                          "fig14_monitor_velocity.png", "fig15_broken_bonds.png"}) {
        SCOPED_TRACE(f);
        ASSERT_TRUE(fs::exists(root / "out" / f));
        const RgbImage img = readPng(root / "out" / f);
        EXPECT_EQ(img.width, 800);
        EXPECT_NO_THROW(requireRendered(img, f));
        EXPECT_EQ(readPngText(root / "out" / f).at("rockslide_stage_key"), "testkey");
    }
    // site.json's path is drawn on Fig. 5 (dark blue), in the right place: along y = 350 m.
    {
        const RgbImage f5 = readPng(root / "out/fig05_source_parts.png");
        long blue = 0;
        for (int y = 0; y < f5.height; ++y)
            for (int x = 0; x < f5.width * 3 / 4; ++x) {
                const auto* q = f5.pixel(x, y);
                if (q[2] > 150 && q[0] < 60 && q[1] < 110) ++blue;
            }
        EXPECT_GT(blue, 300);
    }
    // 13 snapshots (0..60 s every 5 s), every 3rd animated: 0, 15, 30, 45, 60 s.
    EXPECT_TRUE(fs::exists(root / "out/frames/frame_0004.png"));
    EXPECT_FALSE(fs::exists(root / "out/frames/frame_0005.png"));
    EXPECT_TRUE(fs::exists(root / "out/paraview/run.pvd"));
    EXPECT_TRUE(fs::exists(root / "out/paraview/bonds.pvd"));
    EXPECT_TRUE(fs::exists(root / "out/paraview/terrain.vtp"));
    EXPECT_TRUE(fs::exists(root / "out/paraview/particles_0006.vtp"));
    const auto report = nlohmann::json::parse(readFile(root / "out/render.json"));
    EXPECT_EQ(report.at("figures").size(), 10u);  // 8 PNG (fig06 twice) + animation + paraview
    EXPECT_EQ(report.at("figures").at("fig13").at("drawn_from"), "particles");  // no velocity_fields.h5
    // The automatic speed scale is the peak snapshot speed rounded up to a round number.
    double peak = 0;
    const auto p = synthetic::particles();
    for (double t = 0; t <= 60 + 1e-9; t += 5)
        for (const auto& v : synthetic::frameAt(p, t).velocity) peak = std::max(peak, v.norm());
    EXPECT_GE(report.at("speed_scale_m_s").get<double>(), peak);
    EXPECT_LE(report.at("speed_scale_m_s").get<double>(), 1.34 * peak);
    // 70 and 115 s are past the end of this 60 s run: left out, with a note.
    EXPECT_EQ(report.at("notes").size() >= 2, true) << report.dump(2);
}

TEST(RenderStage, Fig13DrawsAnalysesGriddedSpeedWhenThere) {
    const fs::path root = fs::path(ROCKSLIDE_BINARY_DIR) / "stage-render-grid";
    const Upstream u = writeUpstream(root / "in");
    {  // velocity_fields.h5 as analyse writes it: /time, /grid/speed S x rows x cols, CRS grid
        const auto p = synthetic::particles();
        Hdf5File h(u.dirs.at("analyse") / "velocity_fields.h5", Hdf5File::Mode::Create);
        const Raster d = synthetic::dem();
        h.setAttribute("/", "grid_west", d.originX() + kOx);
        h.setAttribute("/", "grid_north", d.originY() + kOy);
        h.setAttribute("/", "cell_size", d.cellSize());
        std::vector<double> times;
        std::vector<float> grid;
        for (double t = 0; t <= 60 + 1e-9; t += 5) {
            times.push_back(t);
            const auto f = synthetic::speedField(synthetic::frameAt(p, t));
            grid.insert(grid.end(), f.speed.data().begin(), f.speed.data().end());
        }
        h.write("/time", times, "s", "simulated time of each snapshot");
        h.write("/grid/speed", grid, "m/s", "volume-weighted mean particle speed per DEM cell",
                {times.size(), std::uint64_t(d.rows()), std::uint64_t(d.cols())});
    }
    fs::remove_all(root / "out");
    fs::create_directories(root / "out");
    nlohmann::json overrides = nlohmann::json::object();
    overrides["figures"] = nlohmann::json::array({"fig13"});
    overrides["width_px"] = 800;
    overrides["height_px"] = 600;
    const Options opts = renderOptions(overrides);  // StageContext keeps a reference
    StageContext ctx(opts, root / "out", u.dirs, root / "scratch", Provenance{}, 1);
    RenderStage().run(ctx);
    const auto report = nlohmann::json::parse(readFile(root / "out/render.json"));
    EXPECT_EQ(report.at("figures").at("fig13").at("drawn_from"), "velocity_fields.h5");
    EXPECT_NO_THROW(requireRendered(readPng(root / "out/fig13_velocity.png"), "fig13"));
}

TEST(RenderStage, MissingDatasetNamesTheFile) {
    const fs::path root = fs::path(ROCKSLIDE_BINARY_DIR) / "stage-render-bad";
    Upstream u = writeUpstream(root / "in");
    {
        Hdf5File h(u.dirs["simulate"] / "simulation.h5", Hdf5File::Mode::Create);  // emptied
        h.setAttribute("/", "origin_x", kOx);
        h.setAttribute("/", "origin_y", kOy);
    }
    fs::create_directories(root / "out");
    const Options opts = renderOptions({{"figures", {"fig15"}}});
    StageContext ctx(opts, root / "out", u.dirs, root / "scratch", Provenance{}, 1);
    try {
        RenderStage().run(ctx);
        FAIL() << "ran without /particles/radius";
    } catch (const IoError& e) {
        EXPECT_NE(e.file().find("simulation.h5"), std::string::npos) << e.what();
    }
}

TEST(RenderStage, OptionsRejectUnknownFigures) {
    RenderStage stage;
    OptionSet set;
    stage.declareOptions(set);
    const OptionSpec* figures = set.find("figures");
    ASSERT_NE(figures, nullptr);
    std::string error, fix;
    figures->normalise(nlohmann::json::array({"fig05", "fig99"}), "/", error, fix);
    EXPECT_NE(error.find("fig99"), std::string::npos) << error;
}

}  // namespace

// Panel times that no snapshot of the run can reach fail when the config is validated, before
// any stage runs, naming both stages' keys (before: after the whole simulation, as a
// "simulation failed at step 0"); times partly beyond the run are still accepted and left out.
TEST(RenderStage, SnapshotTimesBeyondTheSimulatedDurationFailAtValidation) {
    Registry registry;
    registerStages(registry);
    const std::string cfg = std::string(ROCKSLIDE_SOURCE_DIR) + "/configs/tiny_chute.yaml";
    try {
        loadConfig(cfg, registry, {"render.snapshot_times_s=[50, 60]"});
        ADD_FAILURE() << "a 3 s run with panels at 50 and 60 s was accepted";
    } catch (const ConfigError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("render.snapshot_times_s"), std::string::npos) << what;
        EXPECT_NE(what.find("simulate.end_time_s"), std::string::npos) << what;
        EXPECT_NE(what.find("--set render.snapshot_times_s"), std::string::npos) << what;
    }
    EXPECT_NO_THROW(loadConfig(cfg, registry, {"render.snapshot_times_s=[1, 50]"}));
}

}  // namespace rockslide
