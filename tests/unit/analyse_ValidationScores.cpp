#include <gtest/gtest.h>

#include <cmath>

#include "stages/analyse/ValidationScores.hpp"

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
    EXPECT_NEAR(s.spi, (s.csi + 1 - s.d2pc + 1 - 1.0 / 6.0) / 3.0, 1e-12);
}

TEST(ValidationScores, PerfectAndNoSkill) {
    const ValidationScores p = scoresFromCounts({25, 0, 0, 75});
    EXPECT_DOUBLE_EQ(p.csi, 1.0);
    EXPECT_DOUBLE_EQ(p.hss, 1.0);
    EXPECT_DOUBLE_EQ(p.d2pc, 0.0);
    EXPECT_DOUBLE_EQ(p.foc, 1.0);
    EXPECT_DOUBLE_EQ(p.spi, 1.0);
    // A prediction independent of the observation (same rates in both columns): HSS = 0.
    // Observed 20 of 100; predicted 50 of 100 at random: TP 10, FN 10, FP 40, TN 40.
    const ValidationScores r = scoresFromCounts({10, 40, 10, 40});
    EXPECT_NEAR(r.hss, 0.0, 1e-12);
    // Overestimation by a factor 3: FoC 3, SPI's FoC term clipped at 0.
    const ValidationScores o = scoresFromCounts({10, 20, 0, 70});
    EXPECT_DOUBLE_EQ(o.foc, 3.0);
    EXPECT_NEAR(o.spi, (o.csi + 1 - o.d2pc + 0.0) / 3.0, 1e-12);
}

TEST(ValidationScores, ConfusionFromRastersWithBothNegativeDomains) {
    // 4 x 4 grid; observed thickness in the NW 2 x 2, simulated in the top row (4 cells) + one NaN.
    Raster obs(4, 4, 0, 40, 10), sim(4, 4, 0, 40, 10);
    for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) obs.at(c, r) = 3.0;
    for (int c = 0; c < 4; ++c) sim.at(c, 0) = 2.0;
    sim.at(3, 3) = std::nan("");
    // By hand: TP = (0,0),(1,0) = 2; FP = (2,0),(3,0) = 2; FN = (0,1),(1,1) = 2; TN = 16-6-1 = 9.
    const ConfusionMatrix g = confusion(sim, 1.0, obs, 1.0, NegativeDomain::Grid);
    EXPECT_EQ(g.tp, 2);
    EXPECT_EQ(g.fp, 2);
    EXPECT_EQ(g.fn, 2);
    EXPECT_EQ(g.tn, 9);
    // r.avaflow's domain: 5 x observed area = 20 cells, TN = 20 - 6 = 14.
    const ConfusionMatrix f =
        confusion(sim, 1.0, obs, 1.0, NegativeDomain::MultipleOfObserved, 5.0);
    EXPECT_EQ(f.tn, 14);
    // Threshold above the simulated value: no positives.
    EXPECT_EQ(confusion(sim, 2.5, obs, 1.0, NegativeDomain::Grid).tp, 0);
    Raster other(3, 3, 0, 40, 10);
    EXPECT_THROW(confusion(sim, 1, other, 1, NegativeDomain::Grid), std::exception);
}
