#include <gtest/gtest.h>

#include <cmath>

#include "analysis/ValidationScores.hpp"

using namespace rockslide;

TEST(ValidationScores, HandComputedConfusionMatrix) {
    // TP 40, FP 10, FN 20, TN 930 (by hand):
    // CSI = 40/70; HSS = 2(40*930 - 10*20)/(60*950 + 50*940) = 74000/104000;
    // rTP = 40/60, rFP = 10/940, D2PC = sqrt((1/3)^2 + (1/94)^2); FoC = 50/60.
    const ValidationScores s = scoresFromCounts({40, 10, 20, 930});
    EXPECT_NEAR(s.csi, 0.5714285714285714, 1e-12);
    EXPECT_NEAR(s.hss, 0.7115384615384616, 1e-12);
    EXPECT_NEAR(s.rTP, 2.0 / 3.0, 1e-12);
    EXPECT_NEAR(s.rFP, 10.0 / 940.0, 1e-12);
    EXPECT_NEAR(s.d2pc, std::sqrt(1.0 / 9.0 + 1.0 / (94.0 * 94.0)), 1e-12);
    EXPECT_NEAR(s.foc, 50.0 / 60.0, 1e-12);
    // r.avaflow's SPI without a travel ratio: 0.2 (CSI + HSS + 1 - D2PC + sin(pi/2 * 5/6)^5), by
    // hand 0.2 (0.5714286 + 0.7115385 + 0.6664973 + 0.8408467) = 0.55806.
    EXPECT_NEAR(s.spi, 0.5580629367274725, 1e-12);
    EXPECT_TRUE(std::isnan(s.lratio));
    // With L_sim 10 % beyond L_obs: + 0.2 sin(pi/2 / 1.1)^5.
    EXPECT_NEAR(scoresFromCounts({40, 10, 20, 930}, 0.1).spi, 0.7480894863516747, 1e-12);
}

TEST(ValidationScores, PerfectAndNoSkill) {
    const ValidationScores p = scoresFromCounts({25, 0, 0, 75});
    EXPECT_DOUBLE_EQ(p.csi, 1.0);
    EXPECT_DOUBLE_EQ(p.hss, 1.0);
    EXPECT_DOUBLE_EQ(p.d2pc, 0.0);
    EXPECT_DOUBLE_EQ(p.foc, 1.0);
    EXPECT_DOUBLE_EQ(p.spi, 0.8);  // no travel ratio: its 0.2 is missing
    EXPECT_DOUBLE_EQ(scoresFromCounts({25, 0, 0, 75}, 0.0).spi, 1.0);
    // A prediction independent of the observation (same rates in both columns): HSS = 0.
    // Observed 20 of 100; predicted 50 of 100 at random: TP 10, FN 10, FP 40, TN 40.
    const ValidationScores r = scoresFromCounts({10, 40, 10, 40});
    EXPECT_NEAR(r.hss, 0.0, 1e-12);
    // Overestimation by a factor 3: FoC 3, its SPI term 0.2 sin(pi/6)^5 = 0.2 / 32.
    const ValidationScores o = scoresFromCounts({10, 20, 0, 70});
    EXPECT_DOUBLE_EQ(o.foc, 3.0);
    EXPECT_NEAR(o.spi, 0.2 * (o.csi + o.hss + 1 - o.d2pc) + 0.2 / 32.0, 1e-12);
    // Heidke's 2 (TP TN - FP FN), not the (2 TP TN - FP FN) of a misplaced parenthesis.
    const ValidationScores h = scoresFromCounts({5, 3, 2, 10});
    EXPECT_NEAR(h.hss, 2.0 * (50 - 6) / (7.0 * 12 + 8.0 * 13), 1e-12);
    EXPECT_GT(std::abs(h.hss - (2.0 * 50 - 6) / (7.0 * 12 + 8.0 * 13)), 0.01);
}

namespace {
// 4 x 4 grid; observed thickness in the NW 2 x 2, simulated in the top row (4 cells) + one NaN.
struct TopRowOverCorner {
    Raster obs{4, 4, 0, 40, 10}, sim{4, 4, 0, 40, 10};
    TopRowOverCorner() {
        for (int r = 0; r < 2; ++r)
            for (int c = 0; c < 2; ++c) obs.at(c, r) = 3.0;
        for (int c = 0; c < 4; ++c) sim.at(c, 0) = 2.0;
        sim.at(3, 3) = std::nan("");
    }
};
}  // namespace

TEST(ValidationScores, ConfusionFromRastersWithBothNegativeDomains) {
    const TopRowOverCorner grids;
    const Raster &obs = grids.obs, &sim = grids.sim;
    // By hand: TP = (0,0),(1,0) = 2; FP = (2,0),(3,0) = 2; FN = (0,1),(1,1) = 2; TN = 16-6-1 = 9.
    const ConfusionMatrix g = confusion(sim, 1.0, obs, 1.0, NegativeDomain::Grid);
    EXPECT_EQ(g.tp, 2);
    EXPECT_EQ(g.fp, 2);
    EXPECT_EQ(g.fn, 2);
    EXPECT_EQ(g.tn, 9);
    // r.avaflow's domain: observed negatives = 5 x observed area = 20 cells, TN = 20 - FP = 18.
    const ConfusionMatrix f =
        confusion(sim, 1.0, obs, 1.0, NegativeDomain::MultipleOfObserved, 5.0);
    EXPECT_EQ(f.tn, 18);
    // Threshold above the simulated value: no positives.
    EXPECT_EQ(confusion(sim, 2.5, obs, 1.0, NegativeDomain::Grid).tp, 0);
    Raster other(3, 3, 0, 40, 10);
    EXPECT_THROW(confusion(sim, 1, other, 1, NegativeDomain::Grid), std::exception);
}

TEST(ValidationScores, TheConfusionMapHoldsTheSameCellsAsTheCounts) {
    // The grid of the test above: TP (0,0),(1,0); FP (2,0),(3,0); FN (0,1),(1,1); NaN (3,3).
    const TopRowOverCorner grids;
    const Raster &obs = grids.obs, &sim = grids.sim;
    const Raster m = confusionClasses(sim, 1.0, obs, 1.0);
    EXPECT_EQ(m.at(0, 0), 1);
    EXPECT_EQ(m.at(1, 0), 1);
    EXPECT_EQ(m.at(2, 0), 2);
    EXPECT_EQ(m.at(3, 0), 2);
    EXPECT_EQ(m.at(0, 1), 3);
    EXPECT_EQ(m.at(1, 1), 3);
    EXPECT_EQ(m.at(2, 2), 0);
    EXPECT_TRUE(std::isnan(m.at(3, 3)));
    int counts[4] = {0, 0, 0, 0};
    for (double v : m.data())
        if (std::isfinite(v)) ++counts[static_cast<int>(v)];
    const ConfusionMatrix g = confusion(sim, 1.0, obs, 1.0, NegativeDomain::Grid);
    EXPECT_EQ(counts[1], g.tp);
    EXPECT_EQ(counts[2], g.fp);
    EXPECT_EQ(counts[3], g.fn);
    EXPECT_EQ(counts[0], g.tn);
    EXPECT_THROW(confusionClasses(sim, 1, Raster(3, 3, 0, 40, 10), 1), std::exception);
}
