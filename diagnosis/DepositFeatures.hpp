#pragma once
// The deposit summarised as a few features that an observation and a simulation both have, each
// with its noise, and the misfit between them as one chi-square: what `rockslide diagnose` fits
// candidates to and ranks them by (docs/diagnosis.md).
//
// Features, where the observation gives the value (docs/diagnosis.md lists them with units):
//   front_m, tail_m           s_0.99 and s_0.01 of the deposit's volume along the path (m)
//   s10_m, s50_m, s90_m       the 10, 50 and 90 % mass quantiles along the path (m)
//   volume_m3, area_m2        deposit volume (thickness > 0) and area (thickness >= the area
//                             threshold), from the raster or observation.yaml's
//                             deposit_volume_m3 / deposit_area_m2 (which win over the raster's)
//   runout_m, fall_height_m,  observation.yaml's scalars against metrics.json's path_runout_m,
//   duration_s                path_fall_height_m and duration_s
//   beyond_<s>_m              the fraction of the volume beyond chainage s, for each mass_beyond
//                             statement (compared one-sided: only a violated bound counts)
// Groups: the fit group (front, tail, volume, area, scalars, statements) is what candidates are
// fitted to; the held-out group (s10, s50, s90: the shape of the mass distribution along the
// path) is never used to fit and scores the fit.
//
// The misfit of simulated features (the mean over n runs) against the observed ones:
//   chi2 = sum_f ((sim_f - obs_f) / sigma_f)^2,
//   sigma_f^2 = sigma_model,f^2 (1 + 1/n) + sigma_obs,f^2 + floor_f^2,
// sigma_model,f the sample standard deviation of f over the source-seed ensemble of the base
// config (the model's own noise: the observation is one realisation of the process, the
// simulated value the mean of n), sigma_obs,f observation.yaml's <key>_sigma, and a floor that
// keeps a feature the ensemble happens to reproduce exactly (the volume without entrainment)
// from weighing without bound: one cell for chainages (they move in steps of a cell), 1 % for volume, two cells for area,
// 0.05 for fractions, 1 % for scalars.
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "diagnosis/Observation.hpp"
#include "terrain/Raster.hpp"

namespace rockslide {

enum class FeatureGroup { Fit, HeldOut };

struct FeatureSpec {
    std::string name, unit;
    FeatureGroup group = FeatureGroup::Fit;
    double observed = 0;       // the observation's value
    double observedSigma = 0;  // its uncertainty (0 where none is given)
    double floor = 0;          // sigma floor, see above
    // A one-sided statement (mass_beyond): only sim < atLeast or sim > atMost counts.
    double atLeast = std::nan(""), atMost = std::nan("");
};

// The path frame of the grid the runs and the observation share, computed once.
struct PathGrid {
    Raster chainage, offset;  // m, the grid's cells
    double areaThickness = 0.5;  // m: cells at least this thick count towards the area
};

// The features the observation defines (in a fixed order), with their observed values.
std::vector<FeatureSpec> observedFeatures(const Observation& observation, const PathGrid& grid);

// A run's values of `specs`: its deposit thickness (the shared grid) and analyse's metrics.json.
std::vector<double> simulatedFeatures(const std::vector<FeatureSpec>& specs, const Raster& thickness,
                                      const nlohmann::json& metrics, const PathGrid& grid);

// The mean of several runs' feature vectors (a feature NaN in a run is left out of its mean).
std::vector<double> meanFeatures(const std::vector<std::vector<double>>& runs);
// The per-feature sample standard deviation (n - 1) over the runs; 0 for fewer than two values.
std::vector<double> featureScatter(const std::vector<std::vector<double>>& runs);

struct Misfit {
    double chi2 = 0, chi2Fit = 0, chi2HeldOut = 0;
    int features = 0, fitFeatures = 0, heldOutFeatures = 0;
    std::vector<double> z;  // per feature (sim - obs) / sigma; 0 for a statement honoured
    nlohmann::json toJson(const std::vector<FeatureSpec>& specs, const std::vector<double>& simulated) const;
};

// chi2 as defined above for `simulated` the mean of `runs` runs; `scatter` the base ensemble's
// featureScatter. A NaN simulated value (a run without a duration) counts as a z of 10.
Misfit featureMisfit(const std::vector<FeatureSpec>& specs, const std::vector<double>& simulated,
                     const std::vector<double>& scatter, int runs);

// The chi2 that pure noise stays below with probability p, for these features and the base
// ensemble's scatter over `ensembleRuns` runs (a plug-in null): each feature's difference is
// drawn as N(0, sigma_f) with sigma_f^2 = s_f^2 (1 + 1/n) + sigma_obs,f^2 + floor_f^2 (s_f the
// scatter found), and divided by the sigma a fresh ensemble of n runs would estimate, whose
// s^2 / s_f^2 ~ chi2_(n-1) / (n - 1). The sum's p-quantile over 20,000 seeded draws: heavier-
// tailed than chi2_features where the ensemble's scatter dominates a feature's sigma, since a few
// runs estimate it poorly; chi2_features where the floors and the observation's sigma dominate.
double nullChi2Quantile(const std::vector<FeatureSpec>& specs, const std::vector<double>& scatter,
                        int ensembleRuns, double p);

}  // namespace rockslide
