#include "stages/RenderStage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Config.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Hdf5File.hpp"
#include "pipeline/Log.hpp"
#include "pipeline/StageContext.hpp"
#include "render/Animation.hpp"
#include "render/Figures.hpp"
#include "render/NiceNumbers.hpp"
#include "render/ParaviewExport.hpp"
#include "render/PngFile.hpp"
#include "run/SimulationFile.hpp"
#include "stages/SimulateStage.hpp"
#include "terrain/MeshIo.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/SiteData.hpp"
#include "terrain/SiteRelease.hpp"

namespace rockslide {

namespace fs = std::filesystem;

namespace {

const std::vector<std::string> kFigures = {"fig05", "fig06",     "fig07",    "fig12", "fig13",
                                           "fig14", "fig15",     "effects",  "animation", "paraview"};

// Everything is drawn in the simulation's local frame (CONTRACTS.md): x = x_crs - origin_x.
Raster toLocal(const Raster& r, double ox, double oy) {
    Raster out(r.cols(), r.rows(), r.originX() - ox, r.originY() - oy, r.cellSize());
    out.data() = r.data();
    out.setEpsg(r.epsg());
    return out;
}

Raster readLocalRaster(const fs::path& path, double ox, double oy) {
    if (!fs::exists(path))
        throw IoError(path.string(), "missing input raster",
                      "run the upstream stage that writes it");
    return toLocal(readRaster(path), ox, oy);
}

nlohmann::json readJson(const fs::path& path) { return readJsonFile(path); }

std::vector<double> require(const Hdf5File& h, const std::string& path) {
    return requiredDoubles(h, path, "rerun the stage that writes it");
}

// simulation.h5 as the figures take it (not the engine's dem::Simulation).
struct FigureInputs {
    double originX = 0, originY = 0;
    std::vector<double> radius;
    std::vector<int> part;
    int parts = 0;  // P, the source's parts
    std::vector<ParticleFrame> snapshots;
    MonitorSeries monitors;
    BondSeries bonds;
    BondNetwork network;
};

// What the figures need of simulation.h5 (read by the shared reader, run/SimulationFile).
FigureInputs readFigureInputs(const fs::path& file, bool paperFrame) {
    const SimulationFile f = readSimulationFile(file);
    FigureInputs s;
    s.originX = f.originX;
    s.originY = f.originY;
    s.radius = f.radius;
    s.part.assign(f.part.begin(), f.part.end());
    s.parts = f.parts;
    const std::size_t n = f.particles();
    for (std::size_t k = 0; k < f.snapshots(); ++k) {
        ParticleFrame fr;
        fr.time = f.snapshotTime[k];
        fr.position.resize(n);
        fr.velocity.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t o = (k * n + i) * 3;
            fr.position[i] = {f.snapshotPosition[o], f.snapshotPosition[o + 1], f.snapshotPosition[o + 2]};
            fr.velocity[i] = {f.snapshotVelocity[o], f.snapshotVelocity[o + 1], f.snapshotVelocity[o + 2]};
        }
        s.snapshots.push_back(std::move(fr));
    }
    s.monitors.time = f.seriesTime;
    s.monitors.part.assign(f.monitorPart.begin(), f.monitorPart.end());
    // The paper's Fig. 14 plots X/Y/Z in its own frame (+Y down the 320 deg dip direction);
    // simulate writes both that and east/north/up.
    if (paperFrame && !f.monitorVelocityPaper.empty()) {
        s.monitors.velocity = f.monitorVelocityPaper;
        const double az = f.frameYAzimuthDeg;
        s.monitors.frameNote =
            "Paper frame: +Y toward azimuth " +
            (std::isfinite(az) ? std::to_string(std::lround(az)) : std::string("?")) +
            "\xc2\xb0, +X 90\xc2\xb0 clockwise from it, Z up";
    } else {
        s.monitors.velocity = f.monitorVelocity;
        s.monitors.frameNote = "X east, Y north, Z up";
    }
    s.bonds.time = s.monitors.time;
    s.bonds.broken = f.brokenBonds;
    s.bonds.brokenByPart = f.brokenBondsByPart;
    s.bonds.totalBonds = static_cast<double>(f.bondPairs.size()) / 2.0;  // B x 2
    if (!f.bondBreakTime.empty()) {
        s.network.breakTime = f.bondBreakTime;
        for (std::size_t b = 0; b + 1 < f.bondPairs.size(); b += 2)
            s.network.pairs.push_back({f.bondPairs[b], f.bondPairs[b + 1]});
    }
    return s;
}

TriMesh readMesh(const fs::path& file, double ox, double oy) {
    TinResult tin = readMeshHdf5(file);
    if (std::abs(tin.originX - ox) > 1e-6 || std::abs(tin.originY - oy) > 1e-6)
        throw IoError(file.string(), "its local origin differs from simulation.h5's",
                      "rerun simulate after terrain.mesh");
    return std::move(tin.mesh);
}

std::vector<ProfileTrack> readProfileTracks(const fs::path& siteJson, double ox, double oy) {
    const auto j = readJson(siteJson);
    std::vector<ProfileTrack> out;
    if (!j.contains("profiles")) return out;
    for (const auto& p : j.at("profiles")) {
        try {
            out.push_back({p.at("name").get<std::string>(), p.at("from").at(0).get<double>() - ox,
                           p.at("from").at(1).get<double>() - oy,
                           p.at("to").at(0).get<double>() - ox,
                           p.at("to").at(1).get<double>() - oy});
        } catch (const nlohmann::json::exception& e) {
            throw IoError(siteJson.string(), std::string("profiles: ") + e.what());
        }
    }
    return out;
}

// The travel path of Fig. 5: the thalweg crown -> field toe (site.json's polyline runs on past it
// across the river only so that nothing measured along it is capped).
std::vector<std::array<double, 2>> readPath(const fs::path& siteJson, double ox, double oy) {
    std::vector<std::array<double, 2>> out;
    for (const auto& q : sitePathFromJson(readJson(siteJson), siteJson.string()).toFieldToe())
        out.push_back({q[0] - ox, q[1] - oy});
    return out;
}

// A single-map figure as tall as the DEM's shape needs (the map takes 80 % of the width and
// 93 % of the height, see render/MapFigures.cpp), so a wide valley does not float in white;
// never taller than `maxHeight` nor flatter than half the width. Even, for video encoders.
int singleMapHeight(const Raster& dem, int width, int maxHeight) {
    const double aspect = (dem.maxX() - dem.minX()) / (dem.maxY() - dem.minY());
    const double h = 1.1 * 0.80 * width / aspect / 0.93;
    const int out = int(std::clamp(h, 0.5 * width, double(maxHeight)));
    return out - out % 2;
}

struct ProfileSet {
    std::vector<std::string> names;
    std::vector<std::vector<double>> distance, pre, post;
};

ProfileSet readProfiles(const fs::path& file) {
    Hdf5File h(file, Hdf5File::Mode::ReadOnly);
    ProfileSet s;
    if (!h.exists("/profiles")) throw IoError(file.string(), "has no /profiles group");
    auto groups = h.children("/profiles");
    std::sort(groups.begin(), groups.end());
    for (const auto& g : groups) {
        const std::string p = "/profiles/" + g;
        s.names.push_back(h.hasAttribute(p, "name") ? h.stringAttribute(p, "name") : g);
        s.distance.push_back(require(h, p + "/distance"));
        s.pre.push_back(require(h, p + "/pre_event"));
        s.post.push_back(require(h, p + "/post_event"));
    }
    return s;
}

struct Variant {
    std::string label;
    fs::path analyseDir;
};

std::vector<Variant> variantsOf(const Options& o, const fs::path& ownAnalyse) {
    std::vector<Variant> out;
    if (o.isNull("variants")) {
        const std::string label = o.string("variant_label");
        out.push_back({label.empty() ? "simulated" : label, ownAnalyse});
        return out;
    }
    for (const auto& v : o.raw("variants"))
        out.push_back(
            {v.at("label").get<std::string>(), fs::path(v.at("analyse_dir").get<std::string>())});
    return out;
}

// Nearest snapshot to each wanted time; times past the end of the run are dropped.
std::vector<ParticleFrame> framesAt(const std::vector<ParticleFrame>& snaps,
                                    const std::vector<double>& times,
                                    std::vector<double>& dropped) {
    std::vector<ParticleFrame> out;
    std::set<std::size_t> used;
    for (double t : times) {
        if (snaps.empty() || t > snaps.back().time + 1e-9) {
            dropped.push_back(t);
            continue;
        }
        std::size_t best = 0;
        for (std::size_t k = 1; k < snaps.size(); ++k)
            if (std::abs(snaps[k].time - t) < std::abs(snaps[best].time - t)) best = k;
        if (used.insert(best).second) out.push_back(snaps[best]);
    }
    return out;
}

// analyse's gridded speed (velocity_fields.h5: /time (S), /grid/speed S x rows x cols on the
// DEM grid, row 0 north) at each frame's time, in the local frame. Empty when the file is absent
// or holds no field at one of the times (the figure then draws the particles).
std::vector<SpeedField> readSpeedFields(const fs::path& file, const std::vector<ParticleFrame>& frames,
                                        double ox, double oy) {
    std::vector<SpeedField> out;
    if (!fs::exists(file)) return out;
    const Hdf5File h(file, Hdf5File::Mode::ReadOnly);
    if (!h.exists("/grid/speed") || !h.exists("/time")) return out;
    for (const char* a : {"grid_west", "grid_north", "cell_size"})
        if (!h.hasAttribute("/", a))
            throw IoError(file.string(), std::string("has no root attribute '") + a + "'", "rerun analyse");
    const auto time = h.readDoubles("/time");
    const auto dims = h.dims("/grid/speed");
    if (dims.size() != 3 || dims[0] != time.size())
        throw IoError(file.string(), "/grid/speed is not S x rows x cols for the S times of /time", "rerun analyse");
    const auto speed = h.readDoubles("/grid/speed");
    const int rows = int(dims[1]), cols = int(dims[2]);
    const std::size_t cells = std::size_t(rows) * std::size_t(cols);
    for (const auto& f : frames) {
        std::size_t k = 0;
        while (k < time.size() && std::abs(time[k] - f.time) > 1e-6) ++k;
        if (k == time.size()) return {};
        SpeedField sf{f.time, Raster(cols, rows, h.numberAttribute("/", "grid_west") - ox,
                                     h.numberAttribute("/", "grid_north") - oy, h.numberAttribute("/", "cell_size"))};
        std::copy_n(speed.begin() + std::ptrdiff_t(k * cells), cells, sf.speed.data().begin());
        out.push_back(std::move(sf));
    }
    return out;
}

}  // namespace

std::string RenderStage::summary() const {
    return "the paper's figures (5, 6/8/10, 7/9/11, 12-15) off-screen, an animation and ParaView "
           "exports";
}

void RenderStage::declareOptions(OptionSet& o) const {
    o.add("figures", OptionType::StringList,
          "what to make: fig05 fig06 fig07 fig12 fig13 fig14 fig15 effects (the maps of the effects a run has on: "
          "friction map, erosion depth) animation paraview")
        .defaultValue(kFigures)
        .check([](const nlohmann::json& j) -> std::string {
            if (!j.is_array()) return "must be a list";
            for (const auto& f : j)
                if (!f.is_string() || std::find(kFigures.begin(), kFigures.end(),
                                                f.get<std::string>()) == kFigures.end())
                    return "unknown figure " + f.dump() +
                           " (choose from fig05 fig06 fig07 fig12 fig13 fig14 fig15 effects "
                           "animation paraview)";
            return "";
        });
    o.add("width_px", OptionType::Integer, "figure width")
        .unit("1")
        .defaultValue(1600)
        .min(320)
        .max(6000);
    o.add("height_px", OptionType::Integer, "figure height")
        .unit("1")
        .defaultValue(1200)
        .min(240)
        .max(6000);
    o.add("snapshot_times_s", OptionType::NumberList,
          "times of the Fig. 12/13 panels (the nearest snapshot is drawn; later than the run: left "
          "out)")
        .unit("s")
        .defaultValue(std::vector<double>{5, 10, 15, 30, 40, 70, 115})
        .listSize(1, 12);
    o.add("speed_scale_m_s", OptionType::Number,
          "top of the fixed speed colour scale of Fig. 13 and the animation; 0: the run's peak "
          "snapshot speed rounded up")
        .unit("m/s")
        .defaultValue(0.0)
        .min(0);
    o.add("contour_interval_m", OptionType::Number,
          "deposit thickness contour interval; 0: automatic")
        .unit("m")
        .defaultValue(0.0)
        .min(0);
    o.add("view_azimuth_deg", OptionType::Number,
          "where the camera of the 3-D deposit view stands, clockwise from north")
        .unit("deg")
        .defaultValue(215.0)
        .min(0)
        .max(360);
    o.add("view_elevation_deg", OptionType::Number, "camera height angle of the 3-D deposit view")
        .unit("deg")
        .defaultValue(35.0)
        .min(0, true)
        .max(90, true);
    o.add("animation_fps", OptionType::Number, "frames per second of the MP4")
        .unit("1/s")
        .defaultValue(10.0)
        .min(0, true);
    o.add("animation_stride", OptionType::Integer, "animate every n-th snapshot")
        .unit("1")
        .defaultValue(1)
        .min(1);
    o.add("animation_width_px", OptionType::Integer, "animation frame width (height = 3/4 of it)")
        .unit("1")
        .defaultValue(960)
        .min(320)
        .max(4000);
    o.add("monitor_frame", OptionType::String,
          "axes of Fig. 14: paper (the paper's X/Y/Z, /series/monitor_velocity_paper) or local "
          "(east/north/up)")
        .defaultValue("paper")
        .choices({"paper", "local"});
    o.add("mp4", OptionType::Bool, "also encode the frames as MP4 when ffmpeg is on PATH")
        .defaultValue(true);
    o.add("paraview_stride", OptionType::Integer, "export every n-th snapshot to ParaView")
        .unit("1")
        .defaultValue(1)
        .min(1);
    o.add("variant_label", OptionType::String,
          "label of this run in Figs. 6 and 7 (empty: \"simulated\")")
        .defaultValue("");
    o.add("variants", OptionType::Json,
          "swept runs for Figs. 6/8/10 and 7/9/11: [{label, analyse_dir}] (each folder an analyse "
          "output with deposit_thickness.tif and profiles.h5); null: this run only")
        .nullable()
        .defaultValue(nullptr)
        .check([](const nlohmann::json& j) -> std::string {
            if (j.is_null()) return "";
            if (!j.is_array() || j.empty() || j.size() > 6)
                return "must be a list of 1..6 {label, analyse_dir}";
            for (const auto& v : j)
                if (!v.is_object() || !v.contains("label") || !v.contains("analyse_dir") ||
                    !v["label"].is_string() || !v["analyse_dir"].is_string())
                    return "each variant needs a string label and a string analyse_dir";
            return "";
        });
}

std::vector<std::string> RenderStage::inputs(const Options&) const {
    return {"analyse", "simulate", "terrain.ingest", "terrain.mesh", "terrain.site"};
}

void RenderStage::validate(const Options& o, Validator& v) const {
    if (o.isNull("variants")) return;
    for (const auto& var : o.raw("variants")) {
        const fs::path d = var.at("analyse_dir").get<std::string>();
        for (const char* f : {"deposit_thickness.tif", "profiles.h5"})
            if (!fs::exists(d / f))
                v.fail("variants",
                       "variant '" + var.at("label").get<std::string>() + "': " + (d / f).string() +
                           " does not exist",
                       "point analyse_dir at the analyse folder of that run");
    }
}

void RenderStage::validateAcross(const ResolvedConfig& config, Validator& v) const {
    // Times after the run are left out with a note; a list with no time inside the run would
    // fail only once the simulation is done.
    const auto sim = config.options.find("simulate");
    if (sim == config.options.end()) return;
    const double end = SimulateStage::maxSimulatedTime(sim->second);
    const auto times = config.options.at(name()).numbers("snapshot_times_s");
    const double earliest = *std::min_element(times.begin(), times.end());
    if (earliest > end + 1e-9)
        v.fail("snapshot_times_s",
               fmt::format("every time is after the end of the run: the earliest, {:g} s, is later than "
                           "simulate.end_time_s = {:g} s",
                           earliest, end),
               fmt::format("give times up to {:g} s, or raise simulate.end_time_s", end));
}

std::vector<fs::path> RenderStage::externalFiles(const Options& o) const {
    std::vector<fs::path> out;
    if (o.isNull("variants")) return out;
    for (const auto& var : o.raw("variants")) {
        const fs::path d = var.at("analyse_dir").get<std::string>();
        out.push_back(d / "deposit_thickness.tif");
        out.push_back(d / "profiles.h5");
    }
    return out;
}

void RenderStage::run(StageContext& ctx) const {
    const Options& o = ctx.options();
    const auto wanted = o.strings("figures");
    auto want = [&](const std::string& f) {
        return std::find(wanted.begin(), wanted.end(), f) != wanted.end();
    };
    const fs::path siteJsonFile = ctx.inputDir("terrain.site") / "site.json";
    // The parts' names in legends and titles (site.json's release.parts: Wenjiagou's I, II, III).
    std::vector<std::string> partNames;
    if (fs::exists(siteJsonFile))
        for (const auto& p : siteReleaseFromJson(readJson(siteJsonFile), siteJsonFile.string())) partNames.push_back(p.name);
    const FigureOptions fig{int(o.integer("width_px")), int(o.integer("height_px")), "", partNames};
    // "I, II, III", or with the colours of Fig. 12: "I (red), II (green), III (purple)".
    const auto partList = [&](int parts, bool colours) {
        static const char* const colourNames[9] = {"red", "green", "purple", "orange", "blue",
                                                   "brown", "pink", "olive", "cyan"};
        std::string out;
        for (int k = 1; k <= parts; ++k)
            out += (k > 1 ? ", " : "") + sitePartName(partNames, k) +
                   (colours ? std::string(" (") + colourNames[(k - 1) % 9] + ")" : std::string());
        return out;
    };
    const auto stamp = ctx.provenance().attributes();
    nlohmann::json report = {{"figures", nlohmann::json::object()},
                             {"notes", nlohmann::json::array()}};

    const fs::path simDir = ctx.inputDir("simulate"), analyseDir = ctx.inputDir("analyse");
    const fs::path siteDir = ctx.inputDir("terrain.site");
    const FigureInputs sim =
        readFigureInputs(simDir / "simulation.h5", o.string("monitor_frame") == "paper");
    const double ox = sim.originX, oy = sim.originY;
    const Raster dem = readLocalRaster(ctx.inputDir("terrain.ingest") / "dem.tif", ox, oy);
    const auto variants = variantsOf(o, analyseDir);

    const std::size_t steps = wanted.size();
    ctx.progress().begin("rendering", double(steps), "figures");
    std::size_t done = 0;
    auto timed = [&](const std::string& key, const std::string& file, auto&& render) {
        const auto t0 = std::chrono::steady_clock::now();
        const RgbImage img = render();
        writePng(ctx.output(file), img, stamp);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        report["figures"][key] = {
            {"file", file}, {"seconds", s}, {"width", img.width}, {"height", img.height}};
        log::info("[render] {} in {:.2f} s", file, s);
    };
    auto tick = [&](const std::string& what) { ctx.progress().update(double(++done), what); };

    if (want("fig05")) {
        const Raster parts = readLocalRaster(siteDir / "source_parts.tif", ox, oy);
        const auto tracks = readProfileTracks(siteDir / "site.json", ox, oy);
        timed("fig05", "fig05_source_parts.png", [&] {
            return renderSourcePartsMap(dem, parts, tracks, readPath(siteDir / "site.json", ox, oy),
                                        {fig.width, singleMapHeight(dem, fig.width, fig.height),
                                         (sim.parts == 1 ? "Source part " : "Source parts ") +
                                             partList(sim.parts, false) + " and profile lines",
                                         partNames});
        });
        tick("fig05");
    }
    std::vector<DepositVariant> deposits;
    if (want("fig06")) {
        for (const auto& v : variants) {
            // The panel says the run-out when the analyse stage measured one (metrics.json).
            std::string label = v.label;
            const fs::path metrics = v.analyseDir / "metrics.json";
            if (fs::exists(metrics)) {
                const auto m = readJson(metrics);
                if (m.contains("runout_m") && m["runout_m"].is_number())
                    label += ", run-out " +
                             std::to_string(std::lround(m["runout_m"].get<double>())) + " m";
            }
            deposits.push_back(
                {label, readLocalRaster(v.analyseDir / "deposit_thickness.tif", ox, oy)});
        }
        timed("fig06_map", "fig06_deposit_map.png", [&] {
            return renderDepositMaps(dem, deposits, o.number("contour_interval_m"),
                                     {fig.width, fig.height, "Deposit thickness", partNames});
        });
        const TriMesh mesh = readMesh(ctx.inputDir("terrain.mesh") / "mesh.h5", ox, oy);
        timed("fig06_3d", "fig06_deposit_3d.png", [&] {
            return renderDeposit3d(mesh, deposits, o.number("view_azimuth_deg"),
                                   o.number("view_elevation_deg"),
                                   {fig.width, fig.height, "Deposit on the terrain", partNames});
        });
        if (want("paraview")) {
            fs::create_directories(ctx.output("paraview"));
            writeTerrainVtp(ctx.output("paraview") / "terrain.vtp", mesh);
        }
        tick("fig06");
    }
    if (want("fig07")) {
        std::vector<ProfileSet> sets;
        std::vector<std::string> labels;
        for (const auto& v : variants) {
            sets.push_back(readProfiles(v.analyseDir / "profiles.h5"));
            labels.push_back(v.label);
        }
        std::vector<ProfilePanel> panels;
        for (std::size_t k = 0; k < sets.front().names.size(); ++k) {
            ProfilePanel p{
                sets.front().names[k], sets.front().distance[k], sets.front().pre[k], {}};
            for (std::size_t v = 0; v < sets.size(); ++v) {
                if (k >= sets[v].names.size() || sets[v].post[k].size() != p.distance.size())
                    throw IoError((variants[v].analyseDir / "profiles.h5").string(),
                                  "profile " + p.name +
                                      " is missing or sampled differently from the first variant's",
                                  "analyse every variant with the same profiles and DEM");
                p.post.push_back(sets[v].post[k]);
            }
            panels.push_back(std::move(p));
        }
        if (panels.empty())
            throw IoError((analyseDir / "profiles.h5").string(), "holds no profiles");
        timed("fig07", "fig07_profiles.png", [&] {
            return renderProfiles(panels, labels,
                                  {fig.width, fig.height, "Profiles: pre- and post-event surface", partNames});
        });
        tick("fig07");
    }

    double speedMax = o.number("speed_scale_m_s");
    if (speedMax <= 0) {
        double peak = 0;
        for (const auto& f : sim.snapshots)
            for (const auto& v : f.velocity) peak = std::max(peak, v.norm());
        speedMax = niceCeil(peak);  // 1, 1.2, 1.5, 2, ... 8 times a power of ten
    }
    report["speed_scale_m_s"] = speedMax;
    if (want("fig12") || want("fig13")) {
        std::vector<double> dropped;
        const auto frames = framesAt(sim.snapshots, o.numbers("snapshot_times_s"), dropped);
        for (double t : dropped)
            report["notes"].push_back("no snapshot at " + std::to_string(t) +
                                      " s: the run is shorter");
        if (frames.empty())  // the run stopped (mass at rest) before the earliest time
            throw Error(fmt::format("render.snapshot_times_s: the run's last snapshot is at {:g} s, before every "
                                    "time asked for (give an earlier time)",
                                    sim.snapshots.empty() ? 0.0 : sim.snapshots.back().time));
        if (want("fig12")) {
            timed("fig12", "fig12_positions.png", [&] {
                return renderPartPositions(
                    dem, sim.part, frames,
                    {fig.width, fig.height,
                     (sim.parts == 1 ? "Positions of part " : "Positions of parts ") + partList(sim.parts, true),
                     partNames});
            });
            tick("fig12");
        }
        if (want("fig13")) {
            // A gridded speed field with contours when analyse wrote one; else the particles.
            const auto fields = readSpeedFields(analyseDir / "velocity_fields.h5", frames, ox, oy);
            timed("fig13", "fig13_velocity.png", [&] {
                return fields.empty()
                           ? renderSpeedPanels(dem, frames, speedMax, {fig.width, fig.height, "Particle speed (m/s)", partNames})
                           : renderSpeedFields(dem, fields, speedMax, {fig.width, fig.height, "Flow speed (m/s)", partNames});
            });
            report["figures"]["fig13"]["drawn_from"] = fields.empty() ? "particles" : "velocity_fields.h5";
            tick("fig13");
        }
    }
    if (want("fig14")) {
        timed("fig14", "fig14_monitor_velocity.png", [&] {
            return renderMonitorVelocity(
                sim.monitors, {fig.width, fig.height, "Velocity of the monitoring points", partNames});
        });
        tick("fig14");
    }
    if (want("fig15")) {
        timed("fig15", "fig15_broken_bonds.png", [&] { return renderBrokenBonds(sim.bonds, fig); });
        tick("fig15");
    }
    if (want("effects")) {
        // The effects' own maps, for those the run had on (simulate wrote their rasters).
        if (fs::exists(simDir / "friction_applied.tif")) {
            const Raster mu = readLocalRaster(simDir / "friction_applied.tif", ox, oy);
            timed("effect_friction_map", "effect_friction_map.png", [&] {
                return renderFrictionMap(dem, mu, {fig.width, singleMapHeight(dem, fig.width, fig.height),
                                                   "Basal friction applied (simulate.wall_friction_map)", partNames});
            });
        }
        if (fs::exists(simDir / "erosion_depth.tif")) {
            const Raster eroded = readLocalRaster(simDir / "erosion_depth.tif", ox, oy);
            timed("effect_erosion_depth", "effect_erosion_depth.png", [&] {
                return renderErosionDepth(dem, eroded, {fig.width, singleMapHeight(dem, fig.width, fig.height),
                                                        "Depth eroded by basal entrainment", partNames});
            });
        }
        tick("effects");
    }
    const auto stride = [](const std::vector<ParticleFrame>& all, std::int64_t n) {
        std::vector<ParticleFrame> out;
        for (std::size_t k = 0; k < all.size(); k += std::size_t(n)) out.push_back(all[k]);
        if (!all.empty() && (all.size() - 1) % std::size_t(n) != 0) out.push_back(all.back());
        return out;
    };
    if (want("animation")) {
        const auto t0 = std::chrono::steady_clock::now();
        const int w = int(o.integer("animation_width_px"));
        const auto frames = stride(sim.snapshots, o.integer("animation_stride"));
        const auto r = writeAnimation(ctx.output("frames"),
                                      o.flag("mp4") ? ctx.output("animation.mp4") : fs::path(), dem,
                                      frames, speedMax, o.number("animation_fps"),
                                      {w, singleMapHeight(dem, w, w * 3 / 4), "", partNames}, stamp);
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        report["figures"]["animation"] = {
            {"frames", r.frames.size()},
            {"seconds", s},
            {"mp4", r.mp4.empty() ? nlohmann::json(nullptr) : nlohmann::json("animation.mp4")}};
        if (!r.note.empty()) report["notes"].push_back("animation: " + r.note);
        tick("animation");
    }
    if (want("paraview")) {
        const auto t0 = std::chrono::steady_clock::now();
        const auto frames = stride(sim.snapshots, o.integer("paraview_stride"));
        const auto files = writeParaviewSeries(ctx.output("paraview"), {sim.radius, sim.part},
                                               frames, sim.network);
        if (!fs::exists(ctx.output("paraview") / "terrain.vtp"))
            writeTerrainVtp(ctx.output("paraview") / "terrain.vtp",
                            readMesh(ctx.inputDir("terrain.mesh") / "mesh.h5", ox, oy));
        const double s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        report["figures"]["paraview"] = {{"files", files.files.size() + 1}, {"seconds", s}};
        tick("paraview");
    }
    ctx.progress().end();
    report["origin"] = {ox, oy};
    report["provenance"] = ctx.provenance().toJson();
    writeFileAtomic(ctx.output("render.json"), report.dump(2) + "\n");
    ctx.summary()["figures"] = report["figures"].size();
    ctx.summary()["speed_scale_m_s"] = speedMax;
    if (!report["notes"].empty()) ctx.summary()["notes"] = report["notes"];
}

}  // namespace rockslide
