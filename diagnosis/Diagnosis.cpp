#include "diagnosis/Diagnosis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "analysis/Polygons.hpp"
#include "analysis/ValidationScores.hpp"
#include "diagnosis/MassAlongPath.hpp"
#include "diagnosis/PathFrame.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/JsonNumber.hpp"
#include "terrain/RasterIo.hpp"

namespace rockslide {

namespace fs = std::filesystem;

namespace {


// ---- rasters of runs ------------------------------------------------------------------------

void requireGrid(const Raster& a, const Raster& grid, const std::string& what) {
    if (a.cols() != grid.cols() || a.rows() != grid.rows() || std::abs(a.originX() - grid.originX()) > 1e-6 ||
        std::abs(a.originY() - grid.originY()) > 1e-6)
        throw Error(fmt::format("diagnose: {} is not on the DEM's grid ({} x {} against {} x {})", what, a.cols(),
                                a.rows(), grid.cols(), grid.rows()));
}

Raster meanThickness(const std::vector<const Raster*>& runs) {
    Raster out = runs.front()->likeThis(0.0);
    for (std::size_t i = 0; i < out.data().size(); ++i) {
        double sum = 0;
        for (const Raster* r : runs) {
            const double h = r->data()[i];
            sum += std::isfinite(h) ? h : 0.0;
        }
        out.data()[i] = sum / runs.size();
    }
    return out;
}

Raster residualOf(const Raster& simulated, const Raster& observed) {
    Raster r = simulated.likeThis(std::nan(""));
    for (std::size_t i = 0; i < r.data().size(); ++i)
        if (std::isfinite(observed.data()[i])) r.data()[i] = simulated.data()[i] - observed.data()[i];
    return r;
}

// ---- the quadratic response surface --------------------------------------------------------

// Q(t) = a (t - t0) + b (t - t0)^2 through (t0, 0), least squares over the design points.
struct Quadratic {
    double t0 = 0, a = 0, b = 0;
    double operator()(double t) const { return a * (t - t0) + b * (t - t0) * (t - t0); }
};

Quadratic fitQuadratic(double t0, const std::vector<double>& t, const std::vector<double>& y) {
    // Normal equations of [u u^2] c = y, u = t - t0; a NaN value is left out.
    double s11 = 0, s12 = 0, s22 = 0, r1 = 0, r2 = 0;
    int n = 0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        if (!std::isfinite(y[i])) continue;
        const double u = t[i] - t0;
        s11 += u * u, s12 += u * u * u, s22 += u * u * u * u, r1 += u * y[i], r2 += u * u * y[i];
        ++n;
    }
    Quadratic q;
    q.t0 = t0;
    const double det = s11 * s22 - s12 * s12;
    if (n >= 2 && std::abs(det) > 1e-12 * std::max(1.0, s11 * s22)) {
        q.a = (r1 * s22 - r2 * s12) / det;
        q.b = (s11 * r2 - s12 * r1) / det;
    } else if (n >= 1 && s11 > 0) {
        q.a = r1 / s11;  // one point: the line through it
    }
    return q;
}

// ---- candidate maps -------------------------------------------------------------------------

struct Reach {
    double from = 0, to = 0;  // chainage, m
};

Raster reachMask(const PathGrid& grid, const Reach& reach) {
    return reachMask(grid.chainage, reach.from, reach.to);
}

nlohmann::json reachZone(const PathGrid& grid, const Reach& reach, int epsg) {
    const Raster mask = reachMask(grid, reach);
    return {{"chainage_min_m", reach.from},
            {"chainage_max_m", reach.to},
            {"polygon", toGeoJson(traceOutline(mask, 0.5), epsg, {})}};
}

// One candidate's family: the parameter t in [lo, hi], t0 its no-effect value, the design points
// and how a value becomes a run.
struct Family {
    std::string effect;
    std::string parameter, unit;
    double lo = 0, hi = 0, t0 = 0;
    std::vector<double> design;
    int parameterCount = 1;
    std::function<RunSpec(double t, const std::string& name)> spec;
    nlohmann::json zone;  // null: not localised
    Reach reach;
    bool localised = false;
};

}  // namespace

Raster reachMask(const Raster& chainage, double from, double to) {
    Raster m = chainage.likeThis(0.0);
    for (std::size_t i = 0; i < m.data().size(); ++i) {
        const double s = chainage.data()[i];
        m.data()[i] = (s >= from && s <= to) ? 1.0 : 0.0;
    }
    return m;
}

std::filesystem::path writeReachRaster(const std::filesystem::path& file, const Raster& mask, double inside,
                                       double outside, const std::string& description, const std::string& unit) {
    Raster map = mask.likeThis(outside);
    for (std::size_t i = 0; i < map.data().size(); ++i)
        if (mask.data()[i] > 0.5) map.data()[i] = inside;
    GeoTiffOptions o;
    o.bandDescription = description;
    o.unit = unit;
    writeGeoTiff(map, file, o);
    return file;
}

nlohmann::json misfitMeasures(const Observation& obs, const PathGrid& grid, const Raster& thickness,
                              const nlohmann::json& metrics) {
    nlohmann::json out = nlohmann::json::object();
    const PathSamples sim = samplesAlongPath(thickness, grid.chainage, grid.offset);
    double observedRunout = std::nan(""), observedVolume = std::nan("");
    if (obs.hasThickness()) {
        const Raster& o = obs.deposit();
        double ss = 0;
        int n = 0;
        for (std::size_t i = 0; i < o.data().size(); ++i) {
            const double ho = o.data()[i], hs = std::isfinite(thickness.data()[i]) ? thickness.data()[i] : 0.0;
            if (!std::isfinite(ho) || (ho <= 0 && hs <= 0)) continue;
            ss += (hs - ho) * (hs - ho);
            ++n;
        }
        out["thickness_rmse_m"] = numberOrNull(n ? std::sqrt(ss / n) : std::nan(""));
        const PathSamples observed = samplesAlongPath(o, grid.chainage, grid.offset);
        out["earth_movers_distance_m"] = numberOrNull(earthMoversDistance(observed, sim));
        const ValidationScores scores = scoresFromCounts(
            confusion(thickness, grid.areaThickness, o, grid.areaThickness, NegativeDomain::Grid));
        out["csi"] = numberOrNull(scores.csi);
        observedRunout = massQuantile(observed, 0.99);
        observedVolume = observed.total();
    }
    if (obs.scalar("runout_m").given()) observedRunout = obs.scalar("runout_m").value;
    if (obs.scalar("deposit_volume_m3").given()) observedVolume = obs.scalar("deposit_volume_m3").value;
    double runout = massQuantile(sim, 0.99);
    if (obs.scalar("runout_m").given() && metrics.contains("path_runout_m") && metrics["path_runout_m"].is_number())
        runout = metrics["path_runout_m"].get<double>();
    out["runout_error_m"] = numberOrNull(runout - observedRunout);
    out["volume_error_m3"] = numberOrNull(sim.total() - observedVolume);
    return out;
}

namespace {

nlohmann::json meanMeasures(const std::vector<nlohmann::json>& list) {
    nlohmann::json out = nlohmann::json::object();
    if (list.empty()) return out;
    for (auto& [key, v] : list.front().items()) {
        double sum = 0;
        int n = 0;
        for (const auto& m : list)
            if (m.contains(key) && m[key].is_number()) sum += m[key].get<double>(), ++n;
        out[key] = n ? nlohmann::json(sum / n) : nlohmann::json(nullptr);
    }
    return out;
}

std::vector<double> meanAlongPath(const std::vector<const Raster*>& runs, const PathGrid& grid, double start,
                                  double width, int bins) {
    std::vector<double> out(bins, 0.0);
    for (const Raster* r : runs) {
        const auto v = binAlongPath(samplesAlongPath(*r, grid.chainage, grid.offset), start, width, bins);
        for (int b = 0; b < bins; ++b) out[b] += v[b] / runs.size();
    }
    return out;
}

}  // namespace

void checkDiagnosisOptions(const DiagnosisOptions& options) {
    if (options.seeds < 4)
        throw ConfigError("diagnose", "--seeds", fmt::format("{} seeds cannot give a noise floor", options.seeds),
                          "use at least 4 (the scatter of fewer runs is no estimate)");
    if (options.confirmationSeeds < 1)
        throw ConfigError("diagnose", "--confirmation-seeds", "must be >= 1", "give 1 or more");
}

DiagnosisResult diagnose(const Observation& obs, const BaseModel& base, const RunBatch& batch,
                         const DiagnosisOptions& options) {
    const auto t0 = std::chrono::steady_clock::now();
    checkDiagnosisOptions(options);
    if (base.path.size() < 2)
        throw ConfigError("diagnose", "terrain.site", "the site has no path (site.json's \"path\")",
                          "the diagnosis compares along the path: give the site a path");
    const PathFrame frame(base.path);
    PathGrid grid{frame.chainage(base.dem), frame.offset(base.dem), 0.5};
    fs::create_directories(options.inputsDir);

    DiagnosisResult res;
    res.features = observedFeatures(obs, grid);
    const std::size_t n = res.features.size();
    res.zoneOptions.k = options.k;

    auto seedOverride = [&](int k) { return fmt::format("source.seed={}", base.sourceSeed + k); };

    // 1. The noise floor: the base config over K source seeds.
    std::vector<RunSpec> seedRuns;
    for (int k = 0; k < options.seeds; ++k) seedRuns.push_back({fmt::format("seed-{}", k), {seedOverride(k)}});
    const std::vector<RunOutput> seedOut = batch(seedRuns);
    res.simulations += static_cast<int>(seedOut.size());
    std::vector<std::vector<double>> seedFeatures;
    std::vector<const Raster*> seedRasters;
    std::vector<nlohmann::json> seedMeasures;
    for (std::size_t k = 0; k < seedOut.size(); ++k)
        if (!seedOut[k].ok)
            throw Error(fmt::format("diagnose: the base config's run {} failed: {}", seedRuns[k].name, seedOut[k].failure));
    for (const auto& r : seedOut) {
        requireGrid(r.thickness, base.dem, "analyse's deposit_thickness.tif");
        seedFeatures.push_back(simulatedFeatures(res.features, r.thickness, r.metrics, grid));
        seedRasters.push_back(&r.thickness);
        seedMeasures.push_back(misfitMeasures(obs, grid, r.thickness, r.metrics));
    }
    res.baseFeatures = meanFeatures(seedFeatures);
    res.scatter = featureScatter(seedFeatures);
    res.before = featureMisfit(res.features, res.baseFeatures, res.scatter, options.seeds);
    res.noiseChi2 = nullChi2Quantile(res.features, res.scatter, options.seeds, options.noiseQuantile);
    res.beforeMeasures = meanMeasures(seedMeasures);
    const Raster baseMean = meanThickness(seedRasters);

    // Mass along the path: bins of two cells over everything any seed run or the observation holds.
    double sMin = std::numeric_limits<double>::infinity(), sMax = -sMin;
    auto extend = [&](const Raster& t) {
        const PathSamples p = samplesAlongPath(t, grid.chainage, grid.offset);
        for (double s : p.s) sMin = std::min(sMin, s), sMax = std::max(sMax, s);
    };
    for (const Raster* r : seedRasters) extend(*r);
    if (obs.hasThickness()) extend(obs.deposit());
    // The candidates' deposits may lie beyond both: the bins also span the whole path polyline.
    sMin = std::min(sMin, 0.0);
    sMax = std::max(sMax, frame.length());
    res.binWidth = 2 * base.dem.cellSize();
    res.binStart = std::floor(sMin / res.binWidth) * res.binWidth;
    const int bins = std::max(1, static_cast<int>(std::ceil((sMax - res.binStart) / res.binWidth)) + 1);
    res.baseAlongPath = meanAlongPath(seedRasters, grid, res.binStart, res.binWidth, bins);
    res.baseAlongPathSigma.assign(bins, 0.0);
    for (const Raster* r : seedRasters) {
        const auto v = binAlongPath(samplesAlongPath(*r, grid.chainage, grid.offset), res.binStart, res.binWidth, bins);
        for (int b = 0; b < bins; ++b)
            res.baseAlongPathSigma[b] += (v[b] - res.baseAlongPath[b]) * (v[b] - res.baseAlongPath[b]) / (options.seeds - 1);
    }
    for (double& s : res.baseAlongPathSigma) s = std::sqrt(s);

    // Where: misfit zones of the ensemble mean against the observed raster.
    if (obs.hasThickness()) {
        res.observedThickness = obs.deposit();
        res.residualBefore = residualOf(baseMean, obs.deposit());
        res.observedAlongPath = binAlongPath(samplesAlongPath(obs.deposit(), grid.chainage, grid.offset),
                                             res.binStart, res.binWidth, bins);
        std::vector<Raster> copies;
        for (const Raster* r : seedRasters) copies.push_back(*r);
        Raster scatter = ensembleScatter(copies);
        for (double& s : scatter.data()) s = std::isfinite(s) ? s * std::sqrt(1.0 + 1.0 / options.seeds) : s;
        const double obsSigma = std::isfinite(obs.thicknessSigma()) ? obs.thicknessSigma() : 0.0;
        Raster sigma = scatter.likeThis(0.0);
        for (std::size_t i = 0; i < sigma.data().size(); ++i)
            sigma.data()[i] = std::sqrt(scatter.data()[i] * scatter.data()[i] + obsSigma * obsSigma);
        res.zoneOptions.minVolume = chanceZoneVolume(sigma, options.k, options.falseZoneRate, 200, 20080512);
        res.zones = findMisfitZones(res.residualBefore, scatter, obsSigma, grid.chainage, res.zoneOptions);
    }

    // `none` as a candidate: the base model itself.
    CandidateResult none;
    none.effect = "none";
    none.misfit = res.before;
    none.features = res.baseFeatures;
    none.measures = res.beforeMeasures;
    none.score = res.before.chi2;
    none.parameters = nlohmann::json::object();
    none.zone = nullptr;
    none.runs = options.seeds;
    none.massAlongPath = res.baseAlongPath;
    res.candidates.push_back(none);

    if (res.before.chi2 <= res.noiseChi2) {
        res.effect = "none";
        res.candidates.front().weight = 1;
        res.residualAfter = res.residualBefore;
        res.simulations = static_cast<int>(seedOut.size());
        res.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return res;
    }

    // 2. The candidate families.
    std::vector<Family> families;
    const double mu = base.wallFriction;
    const std::string seed0 = seedOverride(0);
    {
        Family f{"calibration", "wall_friction_factor", "1", 0.6, 1.4, 1.0, {0.6, 0.8, 1.2, 1.4}, 1, {}, nullptr, {}, false};
        f.spec = [mu, seed0](double t, const std::string& name) {
            return RunSpec{name, {seed0, fmt::format("simulate.wall_friction={:.6g}", t * mu)}};
        };
        families.push_back(f);
    }
    {
        Family f{"velocity_weakening", "weak_to_static_friction_ratio", "1", 0.25, 1.0, 1.0, {0.25, 0.5, 0.75}, 1, {}, nullptr, {}, false};
        f.spec = [mu, seed0](double t, const std::string& name) {
            return RunSpec{name,
                           {seed0, "simulate.velocity_weakening=true", fmt::format("simulate.weak_friction={:.6g}", t * mu)}};
        };
        families.push_back(f);
    }
    // Localised families: windows over the reach the flow covers.
    double front = 0.0;
    for (const Raster* r : seedRasters) front = std::max(front, massQuantile(samplesAlongPath(*r, grid.chainage, grid.offset), 0.99));
    if (obs.hasThickness()) front = std::max(front, massQuantile(samplesAlongPath(obs.deposit(), grid.chainage, grid.offset), 0.99));
    if (obs.scalar("runout_m").given()) front = std::max(front, obs.scalar("runout_m").value);
    const int windows = 3;
    const int epsg = base.dem.epsg();
    for (int w = 0; w < windows; ++w) {
        const Reach reach{front * w / windows, front * (w + 1) / windows};
        Family f{"friction_zone", "friction_change", "1", -0.6 * mu, 0.6 * mu, 0.0, {-0.4 * mu, 0.4 * mu}, 3, {}, reachZone(grid, reach, epsg), {}, false};
        f.reach = reach;
        f.localised = true;
        const fs::path dir = options.inputsDir;
        f.spec = [=](double t, const std::string& name) {
            const fs::path map = writeReachRaster(dir / (name + ".tif"), reachMask(grid, reach), std::max(0.0, mu + t),
                                                  std::nan(""), "wall friction coefficient of a candidate friction zone "
                                                  "(nodata: the config's)", "1");
            return RunSpec{name, {seed0, "simulate.wall_friction_map=" + map.string()}};
        };
        families.push_back(f);
    }
    // Entrainment: placed where the observation shows erosion, else over the same windows.
    const double es = base.entrainmentGrowthRate > 0 ? base.entrainmentGrowthRate : std::log(2.0) / base.pathLength;
    const double depthMax = 4.0 * std::max(1.0, base.dem.cellSize() / 10.0);
    std::vector<std::pair<Raster, nlohmann::json>> beds;
    if (obs.hasThickness()) {
        Raster eroded = base.dem.likeThis(0.0);
        double sLo = std::numeric_limits<double>::infinity(), sHi = -sLo;
        int cells = 0;
        for (std::size_t i = 0; i < eroded.data().size(); ++i) {
            const double e = obs.erosion().data()[i];
            const bool source = base.sourceMask.data().size() == eroded.data().size() && base.sourceMask.data()[i] > 0.5;
            if (std::isfinite(e) && e > 0.05 && !source) {
                sLo = std::min(sLo, grid.chainage.data()[i]);
                sHi = std::max(sHi, grid.chainage.data()[i]);
                ++cells;
            }
        }
        if (cells >= 3) {
            const Reach reach{sLo, sHi};
            beds.push_back({reachMask(grid, reach), reachZone(grid, reach, epsg)});
            beds.back().second["placed_by"] = "the observation's erosion cells";
        }
    }
    const bool placedByErosion = !beds.empty();
    if (!placedByErosion)
        for (int w = 0; w < windows; ++w) {
            const Reach reach{front * w / windows, front * (w + 1) / windows};
            beds.push_back({reachMask(grid, reach), reachZone(grid, reach, epsg)});
        }
    for (const auto& [mask, zone] : beds) {
        Family f{"entrainment", "erodible_depth", "m", 0.0, depthMax, 0.0,
                 {depthMax / 3, 2 * depthMax / 3, depthMax}, placedByErosion ? 1 : 3, {}, zone, {}, false};
        f.localised = true;
        f.reach = {zone["chainage_min_m"].get<double>(), zone["chainage_max_m"].get<double>()};
        const fs::path dir = options.inputsDir;
        const Raster m = mask;
        f.spec = [=](double t, const std::string& name) {
            const fs::path bed = writeReachRaster(dir / (name + ".tif"), m, t, 0.0,
                                                  "erodible bed depth of a candidate entrainment reach (m)", "m");
            return RunSpec{name,
                           {seed0, fmt::format("simulate.entrainment_growth_rate_per_m={:.6g}", es),
                            "simulate.entrainment_depth_raster=" + bed.string()}};
        };
        families.push_back(f);
    }

    // 3. Design runs of every family in one batch (common random numbers: the first seed), each
    //    family's feature shifts from the first seed's base run emulated by a quadratic.
    std::vector<RunSpec> designRuns;
    std::vector<std::pair<std::size_t, double>> designOf;  // family, t
    for (std::size_t fi = 0; fi < families.size(); ++fi) {
        int j = 0;
        for (double t : families[fi].design) {
            designRuns.push_back(families[fi].spec(t, fmt::format("{}-{}-d{}", families[fi].effect, fi, j++)));
            designOf.push_back({fi, t});
        }
    }
    const std::vector<RunOutput> designOut = batch(designRuns);
    res.simulations += static_cast<int>(designOut.size());
    const std::vector<double>& seed0Features = seedFeatures.front();
    struct Emulated {
        double t = 0, chi2Fit = std::numeric_limits<double>::infinity();
        nlohmann::json design = nlohmann::json::array();
    };
    std::vector<Emulated> best(families.size());
    for (std::size_t fi = 0; fi < families.size(); ++fi) {
        const Family& fam = families[fi];
        std::vector<double> ts;
        std::vector<std::vector<double>> shifts;
        double tLo = fam.t0, tHi = fam.t0;
        for (std::size_t d = 0; d < designOut.size(); ++d) {
            if (designOf[d].first != fi) continue;
            if (!designOut[d].ok) {
                best[fi].design.push_back({{"value", designOf[d].second}, {"failed", designOut[d].failure}});
                continue;
            }
            tLo = std::min(tLo, designOf[d].second);
            tHi = std::max(tHi, designOf[d].second);
            requireGrid(designOut[d].thickness, base.dem, "analyse's deposit_thickness.tif");
            const auto f = simulatedFeatures(res.features, designOut[d].thickness, designOut[d].metrics, grid);
            std::vector<double> shift(n);
            for (std::size_t k = 0; k < n; ++k) shift[k] = f[k] - seed0Features[k];
            ts.push_back(designOf[d].second);
            shifts.push_back(shift);
            const Misfit m = featureMisfit(res.features, f, res.scatter, 1);
            best[fi].design.push_back({{"value", designOf[d].second}, {"chi2_fit", m.chi2Fit}, {"chi2", m.chi2}});
        }
        std::vector<Quadratic> q(n);
        for (std::size_t k = 0; k < n; ++k) {
            std::vector<double> y;
            for (const auto& s : shifts) y.push_back(s[k]);
            q[k] = fitQuadratic(fam.t0, ts, y);
        }
        for (int g = 0; g <= 200; ++g) {
            const double t = tLo + (tHi - tLo) * g / 200.0;
            std::vector<double> predicted(n);
            for (std::size_t k = 0; k < n; ++k) predicted[k] = res.baseFeatures[k] + q[k](t);
            const double c = featureMisfit(res.features, predicted, res.scatter, options.confirmationSeeds).chi2Fit;
            if (c < best[fi].chi2Fit) best[fi] = {t, c, best[fi].design};
        }
    }
    // A localised effect keeps only its best window.
    std::vector<std::size_t> chosen;
    for (const std::string effect : {"calibration", "velocity_weakening", "friction_zone", "entrainment"}) {
        std::size_t pick = families.size();
        for (std::size_t fi = 0; fi < families.size(); ++fi)
            if (families[fi].effect == effect && (pick == families.size() || best[fi].chi2Fit < best[pick].chi2Fit))
                pick = fi;
        if (pick < families.size()) chosen.push_back(pick);
    }

    // 4. Confirmation runs: the emulated best of each chosen family with fresh seeds.
    std::vector<RunSpec> confirmRuns;
    for (std::size_t fi : chosen)
        for (int c = 0; c < options.confirmationSeeds; ++c) {
            RunSpec s = families[fi].spec(best[fi].t, fmt::format("{}-{}-best-s{}", families[fi].effect, fi, c));
            s.overrides.front() = seedOverride(options.seeds + c);
            confirmRuns.push_back(s);
        }
    const std::vector<RunOutput> confirmOut = batch(confirmRuns);
    res.simulations += static_cast<int>(confirmOut.size());
    std::vector<Raster> confirmMeans;
    for (std::size_t ci = 0; ci < chosen.size(); ++ci) {
        const Family& fam = families[chosen[ci]];
        std::vector<std::vector<double>> feats;
        std::vector<const Raster*> rasters;
        std::vector<nlohmann::json> measures;
        double entrained = 0;
        std::string failure;
        for (int c = 0; c < options.confirmationSeeds; ++c) {
            const RunOutput& r = confirmOut[ci * options.confirmationSeeds + c];
            if (!r.ok) {
                failure = r.failure;
                continue;
            }
            requireGrid(r.thickness, base.dem, "analyse's deposit_thickness.tif");
            feats.push_back(simulatedFeatures(res.features, r.thickness, r.metrics, grid));
            rasters.push_back(&r.thickness);
            measures.push_back(misfitMeasures(obs, grid, r.thickness, r.metrics));
            if (r.summary.contains("entrainment") && r.summary["entrainment"].contains("entrained_volume_m3"))
                entrained += r.summary["entrainment"]["entrained_volume_m3"].get<double>() / options.confirmationSeeds;
        }
        CandidateResult c;
        c.effect = fam.effect;
        c.parameterCount = fam.parameterCount;
        if (feats.empty()) {  // every confirmation run failed: the candidate cannot be scored
            c.failure = failure;
            c.misfit.chi2 = std::numeric_limits<double>::infinity();
            c.score = c.misfit.chi2;
            c.runs = static_cast<int>(fam.design.size()) + options.confirmationSeeds;
            c.design = best[chosen[ci]].design;
            c.zone = nullptr;
            c.parameters = nlohmann::json::object();
            res.candidates.push_back(c);
            confirmMeans.push_back(baseMean);
            continue;
        }
        c.features = meanFeatures(feats);
        c.misfit = featureMisfit(res.features, c.features, res.scatter, static_cast<int>(feats.size()));
        c.measures = meanMeasures(measures);
        c.score = c.misfit.chi2 + 2.0 * c.parameterCount;
        c.runs = static_cast<int>(fam.design.size()) + options.confirmationSeeds;
        c.massAlongPath = meanAlongPath(rasters, grid, res.binStart, res.binWidth, bins);
        c.design = best[chosen[ci]].design;
        const double t = best[chosen[ci]].t;
        if (fam.effect == "calibration")
            c.parameters = {{"wall_friction_factor", t}, {"wall_friction", t * mu}, {"wall_friction_change", (t - 1) * mu}};
        else if (fam.effect == "velocity_weakening")
            c.parameters = {{"weak_friction", t * mu}, {"weak_to_static_friction_ratio", t},
                            {"weakening_speed_m_per_s", base.weakeningSpeed}};
        else if (fam.effect == "friction_zone")
            c.parameters = {{"friction_change", t}, {"zone_friction", std::max(0.0, mu + t)},
                            {"chainage_min_m", fam.reach.from}, {"chainage_max_m", fam.reach.to}};
        else
            c.parameters = {{"erodible_depth_m", t}, {"growth_rate_per_m", es}, {"entrained_volume_m3", entrained},
                            {"chainage_min_m", fam.reach.from}, {"chainage_max_m", fam.reach.to}};
        c.zone = fam.localised ? fam.zone : nlohmann::json(nullptr);
        res.candidates.push_back(c);
        confirmMeans.push_back(meanThickness(rasters));
    }

    // 5. Weights, closed fractions, the verdict.
    double bestScore = std::numeric_limits<double>::infinity();
    for (const auto& c : res.candidates) bestScore = std::min(bestScore, c.score);
    double sum = 0;
    for (auto& c : res.candidates)
        sum += (c.weight = std::isfinite(c.score) ? std::exp(-0.5 * (c.score - bestScore)) : 0.0);
    const double gap = res.before.chi2 - static_cast<double>(n);
    for (auto& c : res.candidates) {
        c.weight /= sum;
        // Capped at 1: a candidate that fits better than the noise's expectation has closed it all.
        c.closedFraction = gap > 0 && std::isfinite(c.misfit.chi2)
                               ? std::min(1.0, (res.before.chi2 - c.misfit.chi2) / gap) : 0.0;
    }
    std::vector<std::size_t> order(res.candidates.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return res.candidates[a].weight > res.candidates[b].weight; });
    std::vector<CandidateResult> sorted;
    std::vector<Raster> sortedMeans;
    for (std::size_t i : order) {
        sorted.push_back(res.candidates[i]);
        if (i > 0) sortedMeans.push_back(confirmMeans[i - 1]);
        else sortedMeans.push_back(baseMean);
    }
    // The named effect: the first by weight, except that a recalibration that already brings the
    // misfit within the noise and closes at least 70 % of the gap is preferred to any added physics (a calibration issue, not a
    // missing effect); it then moves to the front of the list.
    auto adequate = [&](const CandidateResult& c) {
        return c.effect != "none" && std::isfinite(c.misfit.chi2) && c.misfit.chi2 <= res.noiseChi2 &&
               c.closedFraction >= 0.7;
    };
    std::size_t top = 0;
    while (top < sorted.size() && sorted[top].effect == "none") ++top;
    if (top == sorted.size()) top = 0;
    for (std::size_t i = 0; i < sorted.size(); ++i)
        if (sorted[i].effect == "calibration" && adequate(sorted[i])) top = i;
    if (top != 0) {
        std::rotate(sorted.begin(), sorted.begin() + static_cast<long>(top), sorted.begin() + static_cast<long>(top) + 1);
        std::rotate(sortedMeans.begin(), sortedMeans.begin() + static_cast<long>(top),
                    sortedMeans.begin() + static_cast<long>(top) + 1);
        top = 0;
    }
    res.candidates = sorted;
    const CandidateResult& lead = res.candidates[top];
    if (lead.effect == "none" || (lead.closedFraction < 0.5 && lead.misfit.chi2 > res.noiseChi2))
        res.effect = "unexplained";
    else
        res.effect = lead.effect;
    // Ambiguous: another candidate that also brings the misfit within the noise and closes 70 % of
    // the gap, or one whose weight is at least a third of the named one's.
    for (std::size_t i = 1; i < res.candidates.size(); ++i) {
        CandidateResult& c = res.candidates[i];
        if (c.effect == "none") continue;
        if ((adequate(c) && adequate(lead)) || c.weight >= lead.weight / 3.0) {
            c.ambiguousWith.push_back(lead.effect);
            res.candidates[top].ambiguousWith.push_back(c.effect);
        }
    }
    if (obs.hasThickness()) res.residualAfter = residualOf(sortedMeans[top], obs.deposit());
    res.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return res;
}

nlohmann::json DiagnosisResult::toJson() const {
    nlohmann::json cands = nlohmann::json::array();
    for (const auto& c : candidates)
        cands.push_back({{"effect", c.effect},
                         {"weight", c.weight},
                         {"score", numberOrNull(c.score)},
                         {"parameter_count", c.parameterCount},
                         {"parameters", c.parameters},
                         {"zone", c.zone},
                         {"misfit_before", {{"chi2", before.chi2}, {"measures", beforeMeasures}}},
                         {"misfit_after", {{"chi2", numberOrNull(c.misfit.chi2)},
                                           {"chi2_fit", c.misfit.chi2Fit},
                                           {"chi2_held_out", c.misfit.chi2HeldOut},
                                           {"measures", c.measures},
                                           {"features", c.misfit.toJson(features, c.features)["features"]}}},
                         {"failure", c.failure.empty() ? nlohmann::json(nullptr) : nlohmann::json(c.failure)},
                         {"closed_fraction", c.effect == "none" ? nlohmann::json(nullptr) : nlohmann::json(c.closedFraction)},
                         {"ambiguous_with", c.ambiguousWith},
                         {"simulations", c.runs},
                         {"design", c.design},
                         {"mass_along_path_m3", c.massAlongPath}});
    nlohmann::json noise = {{"chi2_noise_quantile", noiseChi2},
                            {"features", features.size()},
                            {"scatter", nlohmann::json::object()}};
    for (std::size_t f = 0; f < features.size(); ++f) noise["scatter"][features[f].name] = numberOrNull(scatter[f]);
    return {{"effect", effect},
            {"candidates", cands},
            {"zones", zones.toJson(zoneOptions)["zones"]},
            {"zone_rule", {{"k", zoneOptions.k}, {"min_volume_m3", zoneOptions.minVolume}}},
            {"noise_floor", noise},
            {"misfit_before", before.toJson(features, baseFeatures)},
            {"mass_along_path", {{"bin_start_m", binStart},
                                 {"bin_width_m", binWidth},
                                 {"observed_m3", observedAlongPath},
                                 {"base_m3", baseAlongPath},
                                 {"base_sigma_m3", baseAlongPathSigma}}},
            {"simulations", simulations},
            {"wall_time_s", wallSeconds}};
}

std::string DiagnosisResult::markdown() const {
    std::string md = "# Diagnosis\n\n";
    const std::map<std::string, std::string> says = {
        {"none", "the simulation agrees with the observation within the model's own scatter"},
        {"calibration", "a recalibrated wall friction closes the gap: a calibration issue, not a missing effect"},
        {"friction_zone", "friction that differs over a reach of the path closes the gap"},
        {"velocity_weakening", "friction that weakens at speed closes the gap"},
        {"entrainment", "erosion of the bed along a reach of the path closes the gap"},
        {"unexplained", "no candidate closes at least half the gap: the cause is not among the modelled effects"}};
    md += fmt::format("**Effect: `{}`**: {}.\n\n", effect, says.at(effect));
    md += fmt::format("Gap before: chi2 = {:.1f} over {} features; pure noise stays below {:.1f} (99 %).\n\n",
                      before.chi2, features.size(), noiseChi2);
    if (!zones.zones.empty()) {
        md += "## Where (misfit zones of the seed ensemble's mean against the observed thickness)\n\n";
        md += "| zone | kind | chainage (m) | area (m²) | volume (m³) | z |\n|---|---|---|---|---|---|\n";
        for (const auto& z : zones.zones)
            md += fmt::format("| {} | {} | {:.0f}–{:.0f} | {:.0f} | {:.0f} | {:.1f} |\n", z.id,
                              z.sign > 0 ? "excess" : "deficit", z.chainageMin, z.chainageMax, z.area, z.volume, z.zScore);
        md += "\n";
    }
    md += "## Candidates\n\n| effect | weight | chi2 after | closed | parameters | ambiguous with |\n|---|---|---|---|---|---|\n";
    for (const auto& c : candidates) {
        std::string params;
        for (auto& [k, v] : c.parameters.items())
            params += fmt::format("{}{} = {}", params.empty() ? "" : ", ", k,
                                  v.is_number() ? fmt::format("{:.4g}", v.get<double>()) : v.dump());
        std::string amb;
        for (const auto& a : c.ambiguousWith) amb += (amb.empty() ? "" : ", ") + a;
        md += fmt::format("| {} | {:.3f} | {:.1f} | {} | {} | {} |\n", c.effect, c.weight, c.misfit.chi2,
                          c.effect == "none" ? std::string("—") : fmt::format("{:.0f} %", 100 * c.closedFraction),
                          params.empty() ? "—" : params, amb.empty() ? "—" : amb);
    }
    md += "\n## Misfit before and after (the top candidate)\n\n| measure | before | after |\n|---|---|---|\n";
    const CandidateResult* lead = nullptr;
    for (const auto& c : candidates)
        if (c.effect != "none") { lead = &c; break; }
    for (auto& [k, v] : beforeMeasures.items()) {
        const auto after = lead && lead->measures.contains(k) ? lead->measures[k] : nlohmann::json(nullptr);
        md += fmt::format("| {} | {} | {} |\n", k, v.is_number() ? fmt::format("{:.4g}", v.get<double>()) : "—",
                          after.is_number() ? fmt::format("{:.4g}", after.get<double>()) : "—");
    }
    md += fmt::format("\n{} simulations, {:.0f} s.\n", simulations, wallSeconds);
    return md;
}

}  // namespace rockslide
