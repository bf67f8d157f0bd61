#pragma once
// `rockslide diagnose`: where a simulation misses an observation, which unmodelled effect
// explains it, and how much of the gap that effect closes (docs/diagnosis.md, for users).
//
// 1. Noise floor. The config runs K times (K >= 4) with source-packing seeds seed0 .. seed0+K-1.
//    The runs' features (diagnosis/DepositFeatures.hpp) give the mean and the scatter; their mean
//    thickness against the observed raster gives the misfit zones (diagnosis/MisfitZones.hpp,
//    the scatter times sqrt(1 + 1/K) combined with thickness_sigma_m, |r| > 2 sigma, zones above
//    the chance volume exceeded in 5 % of pure-noise draws).
// 2. Gap. chi2_0, the base ensemble's chi2 against the observation. Below nullChi2Quantile(features,
//    scatter, K, 0.99) the gap is within the model's noise: the effect is `none` and no candidate runs.
// 3. Candidates, each fitted on the fit features through a small design and a quadratic
//    response-surface emulator per feature (Box & Wilson 1951, J. R. Stat. Soc. B 13:1; the
//    design's base point is the seed ensemble itself):
//      calibration          the wall friction scaled by f in [0.6, 1.4] (1 parameter);
//      friction_zone        the wall friction changed by dmu in [-0.3, 0.3] over a reach of the
//                           path [s_a, s_b] (a friction map over every cell of that chainage); the
//                           reach is one of three equal windows from the crown (chainage 0) to
//                           the farthest front of the runs and the observation, chosen by the
//                           emulated fit (3 parameters);
//      velocity_weakening   mu_w = r mu_s, r in [0.25, 1] (1 parameter; U_w the config's);
//      entrainment          an erodible bed of depth d in [0, 4] m over a reach of the path: the
//                           chainage span of the observation's erosion cells (thickness < 0) away
//                           from the source where the raster shows any (1 parameter), else the
//                           windows as for the friction zone (3); the growth rate Es the config's,
//                           or ln 2 / the path length where the config has none.
//    The emulator never extrapolates: the search stays between the design points that ran (a
//    design run that fails, say because the debris left the site, bounds the range there).
//    The emulated best parameters run again with C fresh seeds (confirmation runs, seeds the
//    design did not use): their mean features give the candidate's chi2, fit and held-out.
// 4. Which. Akaike weights over the candidates and `none` (Burnham & Anderson 2002, Model
//    Selection and Multimodel Inference, ch. 2): score = chi2 + 2 k, w ~ exp(-score / 2).
//    closed_fraction = (chi2_0 - chi2_c) / (chi2_0 - n), the share of the gap above the
//    noise's expected chi2 (n, the feature count) that the candidate removes (at most 1). The
//    named effect is the top candidate by weight, except that a recalibration whose chi2 is
//    already below the noise quantile, closing at least 70 % of the gap, is named before any added physics (parsimony: a
//    calibration issue, not a missing effect). It is `unexplained` instead when it closes less
//    than half the gap and its chi2 stays above the noise quantile. Candidates whose weight is
//    at least a third of the named one's, or that like it bring the chi2 below the noise
//    quantile closing 70 % of the gap, are `ambiguous_with` it.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "diagnosis/DepositFeatures.hpp"
#include "diagnosis/MisfitZones.hpp"
#include "terrain/Polyline.hpp"
#include "terrain/Raster.hpp"

namespace rockslide {

// One pipeline run the diagnosis asks for: the base config with these overrides.
struct RunSpec {
    std::string name;                    // unique within a diagnosis: its outputs/<name>/
    std::vector<std::string> overrides;  // key=value, as `rockslide run --set`
};

// What the diagnosis reads back from a run.
struct RunOutput {
    bool ok = true;       // false: the run failed (e.g. the debris left the simulation box)
    std::string failure;  // why, when it failed
    Raster thickness;        // analyse/deposit_thickness.tif, m
    nlohmann::json metrics;  // analyse/metrics.json
    nlohmann::json summary;  // simulate/summary.json
};

// Runs a batch (in parallel where it can) and returns the outputs in the batch's order, a failed
// run marked so (a seed run that fails ends the diagnosis; a design or confirmation run that
// fails is left out: the candidate's range stops short of it).
using RunBatch = std::function<std::vector<RunOutput>(const std::vector<RunSpec>&)>;

// The base config's values the candidates build on (read from its resolved options).
struct BaseModel {
    double wallFriction = 0.2;
    double weakeningSpeed = 4.0;         // m/s
    double entrainmentGrowthRate = 0;    // 1/m, the config's (0: none)
    std::uint64_t sourceSeed = 20080512;
    Raster dem;                          // terrain.site's dem.tif: the grid of candidate maps
    std::vector<Point2> path;            // site.json's path
    double pathLength = 0;               // to the field toe, m
    Raster sourceMask;                   // 1 on the source's cells (parts.tif), else 0
    double sourceThickness = 0;          // mean vertical thickness of the source, m
};

struct DiagnosisOptions {
    int seeds = 4;               // K, >= 4
    int confirmationSeeds = 2;   // C
    double noiseQuantile = 0.99;
    double k = 2.0;              // misfit zones: |r| > k sigma
    double falseZoneRate = 0.05;
    std::filesystem::path inputsDir;  // where candidate friction maps and bed depths are written
};

struct CandidateResult {
    std::string effect;
    int parameterCount = 0;
    nlohmann::json parameters;  // fitted values with units
    nlohmann::json zone;        // {chainage_min_m, chainage_max_m, polygon} or null
    Misfit misfit;              // of the confirmation runs' mean
    std::vector<double> features;
    nlohmann::json measures;    // thickness RMSE, EMD, CSI, run-out and volume errors (means of runs)
    double score = 0, weight = 0, closedFraction = 0;
    int runs = 0;               // simulations this candidate cost
    std::vector<std::string> ambiguousWith;
    std::string failure;        // why its confirmation runs failed (then it has no score)
    std::vector<double> massAlongPath;  // volume per bin of DiagnosisResult::bins, m^3
    nlohmann::json design;      // the design points and their fit chi2
};

struct DiagnosisResult {
    std::string effect;  // none, calibration, friction_zone, velocity_weakening, entrainment, unexplained
    std::vector<FeatureSpec> features;
    std::vector<double> baseFeatures, scatter;
    Misfit before;
    double noiseChi2 = 0;  // nullChi2Quantile
    nlohmann::json beforeMeasures;
    std::vector<CandidateResult> candidates;  // by decreasing weight
    MisfitResult zones;
    MisfitOptions zoneOptions;
    Raster residualBefore, residualAfter;  // mean simulated - observed thickness, m (empty: no raster)
    Raster observedThickness;              // on the grid (empty: no raster)
    // Mass along the path: bins of width binWidth from binStart; observed (empty without a
    // raster), the base ensemble's mean and its per-bin standard deviation.
    double binStart = 0, binWidth = 0;
    std::vector<double> observedAlongPath, baseAlongPath, baseAlongPathSigma;
    int simulations = 0;
    double wallSeconds = 0;
    nlohmann::json toJson() const;
    std::string markdown() const;
};

// Throws ConfigError naming the option for fewer than 4 seeds or no confirmation seed.
void checkDiagnosisOptions(const DiagnosisOptions& options);

// The whole diagnosis, runs through `batch` (checks its options first).
DiagnosisResult diagnose(const Observation& observation, const BaseModel& base, const RunBatch& batch,
                         const DiagnosisOptions& options);

// 1 on the cells whose chainage (PathFrame::chainage) lies in [from, to], else 0: a reach of the
// path across its whole width, where candidates and twins place a friction zone or a bed.
Raster reachMask(const Raster& chainage, double from, double to);

// A raster on `mask`'s grid: `inside` where the mask is above 0.5, `outside` elsewhere (NaN is
// written as nodata), as GeoTIFF with its band description and unit: the friction maps and bed
// depths that candidates and twins run with. Returns `file`.
std::filesystem::path writeReachRaster(const std::filesystem::path& file, const Raster& mask, double inside,
                                       double outside, const std::string& description, const std::string& unit);

// The thickness measures of one run against the observation: thickness_rmse_m (over cells where
// either has a deposit), earth_movers_distance_m, csi, runout_error_m (path run-out minus the
// observed run-out or front), volume_error_m3.
nlohmann::json misfitMeasures(const Observation& observation, const PathGrid& grid, const Raster& thickness,
                              const nlohmann::json& metrics);

}  // namespace rockslide
