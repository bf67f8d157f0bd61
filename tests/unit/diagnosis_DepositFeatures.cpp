// The diagnosis's features and chi2: a uniform deposit block along a straight path gives its mass
// quantiles, volume and area by hand; the misfit's sigma combines the ensemble's scatter (times
// sqrt(1 + 1/n)), the observation's sigma and the floor in quadrature; a one-sided statement
// counts only when violated; the plug-in null quantile is the chi2 quantile where the floors
// dominate, wider where an ensemble of four estimates the scatter, and a residual drawn from the
// null it models exceeds it in about 1 - p of the draws.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "diagnosis/DepositFeatures.hpp"
#include "diagnosis/PathFrame.hpp"
#include "pipeline/Errors.hpp"

using namespace rockslide;

namespace {
const double kCell = 10.0;

// A 100 x 10 grid with the path along its centre row, west to east from x = 0: chainage = x.
PathGrid straightPath(Raster& grid) {
    grid = Raster(100, 10, 0.0, 100.0, kCell, 0.0);
    const PathFrame frame({{0.0, 50.0}, {1000.0, 50.0}});
    return PathGrid{frame.chainage(grid), frame.offset(grid), 0.5};
}
}  // namespace

TEST(DepositFeatures, UniformBlockAlongAStraightPath) {
    Raster grid;
    const PathGrid path = straightPath(grid);
    Raster deposit = grid.likeThis(0.0);
    // Columns 10..29 (x 100..300, centres 105..295), all 10 rows, 2 m thick.
    for (int c = 10; c < 30; ++c)
        for (int r = 0; r < 10; ++r) deposit.at(c, r) = 2.0;
    std::vector<FeatureSpec> specs = {{"front_m", "m"}, {"tail_m", "m"}, {"s50_m", "m"}, {"s10_m", "m"},
                                      {"volume_m3", "m^3"}, {"area_m2", "m^2"}, {"beyond_200_m", "1"}};
    const auto f = simulatedFeatures(specs, deposit, nlohmann::json::object(), path);
    // 20 columns of equal volume: s_q is the centre of column ceil(20 q) (the smallest sample
    // with at least q of the volume behind it).
    EXPECT_NEAR(f[0], 295.0, 1e-9);  // q 0.99: the 20th column
    EXPECT_NEAR(f[1], 105.0, 1e-9);  // q 0.01: the first
    EXPECT_NEAR(f[2], 195.0, 1e-9);  // q 0.5: the 10th
    EXPECT_NEAR(f[3], 115.0, 1e-9);  // q 0.1: the 2nd
    EXPECT_NEAR(f[4], 200 * 2.0 * kCell * kCell, 1e-6);
    EXPECT_NEAR(f[5], 200 * kCell * kCell, 1e-6);
    EXPECT_NEAR(f[6], 0.5, 1e-12);  // columns 20..29 lie beyond s = 200
}

TEST(DepositFeatures, MisfitCombinesTheSigmasInQuadrature) {
    FeatureSpec a{"front_m", "m", FeatureGroup::Fit, 100.0, 3.0, 0.0};
    FeatureSpec b{"s50_m", "m", FeatureGroup::HeldOut, 50.0, 0.0, 2.0};
    FeatureSpec st{"beyond_300_m", "1", FeatureGroup::Fit, 0.5, 0.0, 0.05};
    st.atLeast = 0.5;
    const std::vector<FeatureSpec> specs = {a, b, st};
    // One run: the model's scatter counts twice (the run's and the observation's realisation).
    Misfit m = featureMisfit(specs, {110.0, 47.0, 0.7}, {4.0, 0.0, 0.1}, 1);
    EXPECT_NEAR(m.z[0], 10.0 / std::sqrt(16 * 2 + 9), 1e-12);
    EXPECT_NEAR(m.z[1], -3.0 / 2.0, 1e-12);
    EXPECT_EQ(m.z[2], 0.0);  // 0.7 honours "at least 0.5"
    EXPECT_NEAR(m.chi2Fit, m.z[0] * m.z[0], 1e-12);
    EXPECT_NEAR(m.chi2HeldOut, 2.25, 1e-12);
    EXPECT_EQ(m.fitFeatures, 2);
    EXPECT_EQ(m.heldOutFeatures, 1);
    // The mean of four runs: the scatter counts 1 + 1/4 times; a violated statement counts.
    m = featureMisfit(specs, {110.0, 50.0, 0.3}, {4.0, 0.0, 0.1}, 4);
    EXPECT_NEAR(m.z[0], 10.0 / std::sqrt(16 * 1.25 + 9), 1e-12);
    EXPECT_NEAR(m.z[2], -0.2 / std::sqrt(0.01 * 1.25 + 0.0025), 1e-12);
    EXPECT_NEAR(m.chi2, m.z[0] * m.z[0] + m.z[2] * m.z[2], 1e-12);
    EXPECT_THROW(featureMisfit(specs, {1.0, 2.0}, {0, 0, 0}, 1), Error);
}

TEST(DepositFeatures, NullQuantileMatchesChiSquareWhereTheFloorsDominate) {
    std::vector<FeatureSpec> specs;
    for (int f = 0; f < 5; ++f) specs.push_back({"f" + std::to_string(f), "m", FeatureGroup::Fit, 0.0, 0.0, 1.0});
    // No ensemble scatter: chi2 with 5 degrees of freedom, 99 % quantile 15.086.
    const double q = nullChi2Quantile(specs, std::vector<double>(5, 0.0), 4, 0.99);
    EXPECT_NEAR(q, 15.086, 0.6);
    // Scatter ten times the floor, estimated from 4 runs: a heavier tail.
    const double wide = nullChi2Quantile(specs, std::vector<double>(5, 10.0), 4, 0.99);
    EXPECT_GT(wide, 2 * q);
    EXPECT_LT(nullChi2Quantile(specs, std::vector<double>(5, 10.0), 12, 0.99), wide);
}

TEST(DepositFeatures, NullQuantileHoldsItsCoverageOnDrawnEnsembles) {
    // Draw what the diagnosis sees under the null: 4 ensemble runs and one observation from the
    // same distribution per feature; chi2 of the ensemble's mean against the observation with the
    // ensemble's own scatter. Compare with the quantile computed from the true scatter (the
    // plug-in uses the found one; with the true one the coverage must be right).
    const int features = 6, runs = 4, trials = 4000;
    std::vector<FeatureSpec> specs;
    for (int f = 0; f < features; ++f) specs.push_back({"f", "m", FeatureGroup::Fit, 0.0, 0.0, f < 3 ? 1.0 : 0.1});
    const std::vector<double> trueSigma = {0.5, 2.0, 1.0, 3.0, 1.0, 0.5};
    const double q = nullChi2Quantile(specs, trueSigma, runs, 0.95);
    std::mt19937_64 rng(7);
    std::normal_distribution<double> normal;
    int above = 0;
    for (int t = 0; t < trials; ++t) {
        std::vector<std::vector<double>> ens(runs, std::vector<double>(features));
        std::vector<FeatureSpec> obs = specs;
        for (int f = 0; f < features; ++f) {
            const double floorNoise = specs[f].floor * normal(rng);  // the floor as a real noise
            obs[f].observed = trueSigma[f] * normal(rng) + floorNoise;
            for (auto& r : ens) r[f] = trueSigma[f] * normal(rng);
        }
        const Misfit m = featureMisfit(obs, meanFeatures(ens), featureScatter(ens), runs);
        above += m.chi2 > q;
    }
    const double rate = static_cast<double>(above) / trials;
    EXPECT_NEAR(rate, 0.05, 0.015);
}
