#include "diagnosis/DiagnoseCommand.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>

#include <fmt/format.h>

#include "diagnosis/DiagnosisFigures.hpp"
#include "diagnosis/PathFrame.hpp"
#include "ensemble/ProcessPool.hpp"
#include "pipeline/AtomicFile.hpp"
#include "pipeline/Config.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Log.hpp"
#include "pipeline/Progress.hpp"
#include "pipeline/Provenance.hpp"
#include "pipeline/Registry.hpp"
#include "pipeline/Runner.hpp"
#include "terrain/Polyline.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/SiteData.hpp"

namespace rockslide {

namespace fs = std::filesystem;

namespace {

const char* kTerrainStages[] = {"terrain.site", "terrain.ingest", "terrain.mesh", "terrain.products"};

std::string stageList(const std::vector<std::string>& stages) {
    std::string s = "stages=[";
    for (std::size_t i = 0; i < stages.size(); ++i) s += (i ? ", " : "") + stages[i];
    return s + "]";
}

// The config checked whole, and the stages each run needs (the config's, without render).
struct Prepared {
    ResolvedConfig config;
    std::vector<std::string> runStages;
    fs::path runsDir;
    std::vector<std::string> overrides;  // the user's --set plus output_dir and stages
};

Prepared prepare(const fs::path& configFile, std::vector<std::string> overrides, const fs::path& runsDir,
                 const Registry& registry) {
    Prepared p;
    p.config = loadConfig(configFile, registry, overrides);
    for (const auto& s : p.config.stages)
        if (s != "render") p.runStages.push_back(s);
    for (const char* need : {"terrain.site", "source", "simulate", "analyse"})
        if (std::find(p.runStages.begin(), p.runStages.end(), need) == p.runStages.end())
            throw ConfigError(configFile.string(), "stages", fmt::format("the config has no '{}' stage", need),
                              "the diagnosis runs terrain.site .. analyse: use a whole-pipeline config");
    p.runsDir = fs::absolute(runsDir);
    overrides.push_back("output_dir=" + p.runsDir.string());
    overrides.push_back(stageList(p.runStages));
    p.overrides = overrides;
    // Every run's config loads (a bad --set fails here, before anything runs).
    loadConfig(configFile, registry, p.overrides);
    return p;
}

// Runs the terrain stages here and reads what the candidates need of them.
BaseModel terrainBase(const Prepared& p, const Registry& registry) {
    std::vector<std::string> terrain;
    for (const auto& s : p.runStages)
        if (std::find(std::begin(kTerrainStages), std::end(kTerrainStages), s) != std::end(kTerrainStages))
            terrain.push_back(s);
    std::vector<std::string> overrides = p.overrides;
    overrides.push_back(stageList(terrain));
    overrides.push_back("run=terrain");
    RunRequest req;
    req.configFile = p.config.file;
    req.overrides = overrides;
    req.threads = 1;
    const RunReport report = Runner(registry).run(loadConfig(p.config.file, registry, overrides), req);
    fs::path siteDir;
    for (const auto& s : report.stages)
        if (s.stage == "terrain.site") siteDir = s.dir;
    BaseModel base;
    const Options& sim = p.config.options.at("simulate");
    base.wallFriction = sim.number("wall_friction");
    base.weakeningSpeed = sim.number("weakening_speed_m_per_s");
    base.entrainmentGrowthRate = sim.number("entrainment_growth_rate_per_m");
    base.sourceSeed = static_cast<std::uint64_t>(p.config.options.at("source").integer("seed"));
    if (fs::exists(siteDir / "source_thickness.tif")) {
        const Raster t = readRaster(siteDir / "source_thickness.tif");
        double sum = 0;
        int n = 0;
        for (double v : t.data())
            if (std::isfinite(v) && v > 0) sum += v, ++n;
        base.sourceThickness = n ? sum / n : 0.0;
    }
    base.dem = readRaster(siteDir / "dem.tif");
    const fs::path siteFile = siteDir / "site.json";
    const SitePath path = sitePathFromJson(nlohmann::json::parse(readFile(siteFile)), siteFile.string());
    base.path = path.points;
    base.pathLength = path.points.size() >= 2 ? path.fieldToeChainage() : 0.0;
    if (fs::exists(siteDir / "source_parts.tif")) {
        base.sourceMask = readRaster(siteDir / "source_parts.tif");
        for (double& v : base.sourceMask.data()) v = std::isfinite(v) && v > 0 ? 1.0 : 0.0;
    }
    return base;
}

RunOutput readRun(const fs::path& runDir) {
    RunOutput o;
    o.thickness = readRaster(runDir / "analyse" / "deposit_thickness.tif");
    o.metrics = nlohmann::json::parse(readFile(runDir / "analyse" / "metrics.json"));
    o.summary = nlohmann::json::parse(readFile(runDir / "simulate" / "summary.json"));
    return o;
}

// Runs specs as child processes of one thread each, in `slots`. Runs that need the same stage
// key (the terrain, a seed's source) compute it once under the stage lock.
class ProcessBatch {
  public:
    ProcessBatch(const Prepared& p, ProcessSlots& slots) : m_p(p), m_slots(slots), m_exe(selfExecutable()) {}

    std::vector<RunOutput> operator()(const std::vector<RunSpec>& specs, const std::string& what) {
        std::vector<ProcessJob> jobs;
        std::vector<std::string> names;
        std::set<std::string> seen;
        for (const auto& s : specs) {
            if (!seen.insert(s.name).second) throw Error("diagnose: two runs named " + s.name);
            std::vector<std::string> all = m_p.overrides;
            all.insert(all.end(), s.overrides.begin(), s.overrides.end());
            all.push_back("run=" + s.name);
            jobs.push_back(pipelineRunJob(m_exe, m_p.config.file, 1, all, m_p.runsDir / "logs" / (s.name + ".log")));
            names.push_back(s.name);
        }
        Progress progress("diagnose");
        progress.begin(what + ", " + m_slots.describe(), static_cast<double>(jobs.size()), "runs");
        std::size_t done = 0;
        const auto outcomes = runProcesses(jobs, m_slots, [&](std::size_t, const ProcessOutcome&) {
            progress.update(static_cast<double>(++done));
        });
        progress.end();
        std::vector<RunOutput> out;
        for (std::size_t i = 0; i < jobs.size(); ++i) {
            if (outcomes[i].exitCode != 0) {
                RunOutput failed;
                failed.ok = false;
                failed.failure = failureText(jobs[i], outcomes[i]);
                out.push_back(failed);
                continue;
            }
            out.push_back(readRun(m_p.runsDir / names[i]));
        }
        return out;
    }

  private:
    const Prepared& m_p;
    ProcessSlots& m_slots;
    fs::path m_exe;
};

void writeResidual(const Raster& r, const fs::path& file, const std::string& what, const nlohmann::json& prov) {
    if (r.cols() == 0) return;
    GeoTiffOptions o;
    o.bandDescription = what;
    o.unit = "m";
    o.metadata["provenance"] = prov.dump();
    writeGeoTiff(r, file, o);
}

nlohmann::json provenanceOf(const fs::path& config, const std::vector<std::string>& overrides) {
    return {{"code_version", codeVersionString()},
            {"created_utc", utcNowIso8601()},
            {"config_file", fs::absolute(config).string()},
            {"overrides", overrides}};
}

}  // namespace

DiagnosisResult runDiagnoseCommand(const DiagnoseRequest& request, const Registry& registry) {
    if (!request.slots && request.jobs < 1)
        throw ConfigError("diagnose", "--jobs", "must be >= 1", "give --jobs 1 or more");
    checkDiagnosisOptions(request.options);  // before the terrain runs
    // The observation first: a bad folder fails before anything runs.
    Observation::inspect(request.observation);
    if (fs::absolute(request.observation).lexically_normal() == fs::absolute(request.outDir).lexically_normal())
        throw ConfigError("diagnose", "--out", "the output folder is the observation folder",
                          "give another --out: the observation stays as it is");
    const Prepared p = prepare(request.config, request.overrides, request.outDir / "runs", registry);
    const BaseModel base = terrainBase(p, registry);
    const Observation obs = Observation::read(request.observation, base.dem);
    DiagnosisOptions options = request.options;
    options.inputsDir = fs::absolute(request.outDir / "inputs");
    const std::shared_ptr<ProcessSlots> slots =
        request.slots ? request.slots : std::make_shared<LocalSlots>(request.jobs);
    ProcessBatch runner(p, *slots);
    int batchNo = 0;
    const char* names[] = {"seed ensemble", "candidate designs", "confirmation runs"};
    const RunBatch batch = [&](const std::vector<RunSpec>& specs) {
        return runner(specs, names[std::min(batchNo++, 2)]);
    };
    DiagnosisResult result = diagnose(obs, base, batch, options);

    const fs::path out = request.outDir;
    fs::create_directories(out);
    nlohmann::json j = result.toJson();
    j["provenance"] = provenanceOf(request.config, request.overrides);
    j["provenance"]["observation"] = fs::absolute(request.observation).string();
    j["provenance"]["observation_files"] = nlohmann::json::array();
    for (const auto& f : Observation::files(request.observation)) j["provenance"]["observation_files"].push_back(f.filename().string());
    j["provenance"]["jobs"] = slots->capacity();
    j["provenance"]["slots"] = slots->describe();
    j["provenance"]["seeds"] = options.seeds;
    j["provenance"]["confirmation_seeds"] = options.confirmationSeeds;
    j["observation"] = obs.toJson();
    j["units"] = {{"chi2", "1"}, {"weight", "1"}, {"closed_fraction", "1"}, {"mass_along_path", "m^3 per bin"},
                  {"chainage", "m"}};
    writeResidual(result.residualBefore, out / "residual_before.tif",
                  "simulated (seed ensemble mean) minus observed deposit thickness (m)", j["provenance"]);
    writeResidual(result.residualAfter, out / "residual_after.tif",
                  "simulated (top candidate, confirmation runs' mean) minus observed deposit thickness (m)",
                  j["provenance"]);
    std::string csv = "# mass along the path: volume per chainage bin (m^3); chainage in m\n";
    csv += "chainage_from_m,chainage_to_m,observed_m3,base_mean_m3,base_sigma_m3";
    for (const auto& c : result.candidates)
        if (c.effect != "none") csv += "," + c.effect + "_m3";
    csv += "\n";
    for (std::size_t b = 0; b < result.baseAlongPath.size(); ++b) {
        csv += fmt::format("{:.1f},{:.1f},{},{:.6g},{:.6g}", result.binStart + b * result.binWidth,
                           result.binStart + (b + 1) * result.binWidth,
                           b < result.observedAlongPath.size() ? fmt::format("{:.6g}", result.observedAlongPath[b]) : "",
                           result.baseAlongPath[b], result.baseAlongPathSigma[b]);
        for (const auto& c : result.candidates)
            if (c.effect != "none") csv += fmt::format(",{:.6g}", b < c.massAlongPath.size() ? c.massAlongPath[b] : 0.0);
        csv += "\n";
    }
    writeFileAtomic(out / "mass_along_path.csv", csv);
    writeDiagnosisFigures(result, base.dem, out / "figures", {{"provenance", j["provenance"].dump()}});
    writeFileAtomic(out / "diagnosis.md", result.markdown());
    writeFileAtomic(out / "diagnosis.json", j.dump(2) + "\n");
    return result;
}

const std::vector<std::string>& twinEffects() {
    static const std::vector<std::string> effects = {"none",        "calibration",   "friction_zone", "velocity_weakening",
                                                     "entrainment", "terrain_change"};
    return effects;
}

nlohmann::json runTwinCommand(const TwinRequest& request, const Registry& registry) {
    const auto& effects = twinEffects();
    if (std::find(effects.begin(), effects.end(), request.effect) == effects.end())
        throw ConfigError("twin", "--effect", fmt::format("unknown effect '{}'", request.effect),
                          "one of none, calibration, friction_zone, velocity_weakening, entrainment, terrain_change");
    const fs::path out = fs::absolute(request.outDir);
    const fs::path runs = out.string() + ".runs";
    const fs::path truthFile = out.string() + ".truth.json";
    const Prepared p = prepare(request.config, request.overrides, runs, registry);
    const BaseModel base = terrainBase(p, registry);
    if (base.path.size() < 2)
        throw ConfigError(request.config.string(), "terrain.site", "the site has no path", "twins are placed along the path");

    // The draw: one generator per (seed, effect), documented ranges (docs/diagnosis.md).
    std::seed_seq seq{static_cast<std::uint64_t>(request.seed), static_cast<std::uint64_t>(std::hash<std::string>{}(request.effect))};
    std::mt19937_64 rng(seq);
    auto uniform = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    auto sign = [&] { return uniform(0, 1) < 0.5 ? -1.0 : 1.0; };
    const double mu = base.wallFriction;
    const double L = base.pathLength;
    const fs::path inputs = runs / "inputs";
    fs::create_directories(inputs);
    const PathFrame frame(base.path);
    const Raster chainage = frame.chainage(base.dem);
    // Every draw first (the same whatever the retries below).
    const double calibrationChange = sign() * uniform(0.15, 0.3) * mu;
    const double weakRatio = uniform(0.4, 0.7);
    const double zoneFrom = uniform(0.2, 0.5) * L, zoneLength = uniform(0.15, 0.25) * L;
    const double zoneChange = sign() * uniform(0.3, 0.5) * mu;
    const double bedFrom = uniform(0.3, 0.55) * L, bedLength = uniform(0.15, 0.25) * L;
    const double depthMax = 4.0 * std::max(1.0, base.dem.cellSize() / 10.0);
    const double bedDepth = uniform(0.4, 0.8) * depthMax;
    const double es = base.entrainmentGrowthRate > 0 ? base.entrainmentGrowthRate : std::log(2.0) / L;
    const double bermAt = uniform(0.55, 0.7) * L, bermHeight = uniform(0.4, 0.7) * base.sourceThickness;
    const double bermSd = 2 * base.dem.cellSize();

    // The effect at `scale` (1: as drawn) as overrides, its truth beside them.
    auto build = [&](double scale, std::vector<std::string>& overrides, nlohmann::json& truth) {
        truth = {{"effect", request.effect}, {"seed", request.seed}, {"expected", request.effect}};
        overrides.clear();
        if (request.effect == "calibration") {
            const double change = scale * calibrationChange;
            overrides.push_back(fmt::format("simulate.wall_friction={:.6g}", mu + change));
            truth["parameters"] = {{"wall_friction", mu + change}, {"wall_friction_change", change}};
            truth["strength"] = {{"name", "wall_friction_change"}, {"value", change}};
        } else if (request.effect == "velocity_weakening") {
            const double ratio = 1.0 - scale * (1.0 - weakRatio);
            overrides.push_back("simulate.velocity_weakening=true");
            overrides.push_back(fmt::format("simulate.weak_friction={:.6g}", ratio * mu));
            truth["parameters"] = {{"weak_friction", ratio * mu}, {"weak_to_static_friction_ratio", ratio}};
            truth["strength"] = {{"name", "weak_friction"}, {"value", ratio * mu}};
        } else if (request.effect == "friction_zone") {
            const double change = scale * zoneChange;
            const fs::path map = inputs / fmt::format("twin_friction_zone_{:.3f}.tif", scale);
            writeReachRaster(map, reachMask(chainage, zoneFrom, zoneFrom + zoneLength), mu + change, std::nan(""),
                             "wall friction coefficient of the twin's friction zone", "1");
            overrides.push_back("simulate.wall_friction_map=" + map.string());
            truth["parameters"] = {{"friction_change", change}, {"zone_friction", mu + change}};
            truth["zone"] = {{"chainage_min_m", zoneFrom}, {"chainage_max_m", zoneFrom + zoneLength}};
            truth["strength"] = {{"name", "friction_change"}, {"value", change}};
        } else if (request.effect == "entrainment") {
            const double depth = scale * bedDepth;
            const fs::path bed = inputs / fmt::format("twin_bed_depth_{:.3f}.tif", scale);
            writeReachRaster(bed, reachMask(chainage, bedFrom, bedFrom + bedLength), depth, 0.0, "erodible bed depth of the twin (m)", "m");
            overrides.push_back(fmt::format("simulate.entrainment_growth_rate_per_m={:.6g}", es));
            overrides.push_back("simulate.entrainment_depth_raster=" + bed.string());
            truth["parameters"] = {{"erodible_depth_m", depth}, {"growth_rate_per_m", es}};
            truth["zone"] = {{"chainage_min_m", bedFrom}, {"chainage_max_m", bedFrom + bedLength}};
        } else if (request.effect == "terrain_change") {
            // A berm across the path that the diagnosis's terrain does not have: no candidate
            // models it, so the right answer is `unexplained`. A Gaussian ridge of height H and
            // standard deviation two cells along the path, across the whole DEM.
            const double height = scale * bermHeight;
            Raster dem = base.dem;
            for (std::size_t i = 0; i < dem.data().size(); ++i) {
                const double u = (chainage.data()[i] - bermAt) / bermSd;
                dem.data()[i] += height * std::exp(-0.5 * u * u);
            }
            GeoTiffOptions o;
            o.bandDescription = "elevation of the twin's terrain: the site's with a berm across the path (m)";
            o.unit = "m";
            const fs::path file = inputs / fmt::format("twin_dem_{:.3f}.tif", scale);
            writeGeoTiff(dem, file, o);
            overrides.push_back("terrain.ingest.dem=" + file.string());
            truth["expected"] = "unexplained";
            truth["parameters"] = {{"berm_chainage_m", bermAt}, {"berm_height_m", height}, {"berm_sd_m", bermSd}};
            truth["zone"] = {{"chainage_min_m", bermAt - 2 * bermSd}, {"chainage_max_m", bermAt + 2 * bermSd}};
            truth["strength"] = {{"name", "berm_height_m"}, {"value", height}};
        }
        const std::uint64_t sourceSeed = base.sourceSeed + 1000 + request.seed;
        overrides.push_back(fmt::format("source.seed={}", sourceSeed));
        truth["source_seed"] = sourceSeed;
        truth["strength_scale"] = scale;
        truth["overrides"] = overrides;
    };

    // A draw whose run fails (the debris leaves the site, say) is halved towards no effect, at
    // most three times; the truth records the scale that ran.
    LocalSlots one(1);
    ProcessBatch runner(p, one);
    nlohmann::json truth;
    std::vector<std::string> overrides;
    RunOutput run;
    std::string runName;
    std::vector<std::string> failures;
    for (double scale = 1.0; failures.size() < 4; scale /= 2) {
        build(scale, overrides, truth);
        runName = fmt::format("twin-{}", failures.size());
        run = runner({{RunSpec{runName, overrides}}}, "twin").front();
        if (run.ok) break;
        failures.push_back(run.failure);
    }
    if (!run.ok) throw Error("twin: the run failed at every strength tried; the last: " + failures.back());
    if (!failures.empty()) truth["failed_at_larger_strengths"] = failures;
    // The observation: deposit minus erosion depth (a post- minus pre-event difference).
    Raster observed = run.thickness;
    double eroded = 0;
    const fs::path erosion = runs / runName / "simulate" / "erosion_depth.tif";
    if (fs::exists(erosion)) {
        const Raster e = readRaster(erosion);
        for (std::size_t i = 0; i < observed.data().size() && i < e.data().size(); ++i)
            if (std::isfinite(e.data()[i])) observed.data()[i] -= e.data()[i];
        if (run.summary.contains("entrainment")) eroded = run.summary["entrainment"]["entrained_volume_m3"].get<double>();
    }
    if (request.effect == "entrainment") truth["strength"] = {{"name", "entrained_volume_m3"}, {"value", eroded}};
    fs::create_directories(out);
    GeoTiffOptions o;
    o.bandDescription = "deposit thickness, post- minus pre-event surface (m); below zero: erosion";
    o.unit = "m";
    o.metadata["provenance"] = provenanceOf(request.config, request.overrides).dump();
    writeGeoTiff(observed, out / Observation::kThicknessFile, o);
    const double cell = base.dem.cellSize();
    const double runout = run.metrics.value("path_runout_m", std::nan(""));
    writeFileAtomic(out / Observation::kYamlFile,
                    fmt::format("# A synthetic observation (rockslide twin, seed {}): its truth is kept apart.\n"
                                "runout_m: {:.1f}\nrunout_m_sigma: {:.1f}\nthickness_sigma_m: 0.2\n",
                                request.seed, runout, cell));
    truth["observation"] = out.string();
    truth["provenance"] = provenanceOf(request.config, request.overrides);
    writeFileAtomic(truthFile, truth.dump(2) + "\n");
    return truth;
}

}  // namespace rockslide
