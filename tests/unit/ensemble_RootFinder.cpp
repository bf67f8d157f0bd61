#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "ensemble/RootFinder.hpp"

using namespace rockslide;

TEST(RootFinder, IllinoisFindsTheRootOfACubic) {
    // x^3 - 2x - 5 = 0 (Wallis' example): x = 2.0945514815423265.
    int calls = 0;
    const RootResult r = illinoisRoot(
        [&](double x) {
            ++calls;
            return x * x * x - 2 * x - 5;
        },
        2.0, 3.0, 1e-14, 1e-12, 50);
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(r.x, 2.0945514815423265, 1e-11);
    EXPECT_EQ(r.evaluations, calls);
    EXPECT_EQ(r.history.size(), static_cast<std::size_t>(calls));
    // Plain regula falsi needs ~30 evaluations here; Illinois is superlinear.
    EXPECT_LE(calls, 12);
}

TEST(RootFinder, ConvexDecreasingFunctionLikeARunOutCurve) {
    // Run-out L(mu) = 2000 + 1000/mu (m), target 4170 m -> mu = 1000/2170.
    const RootResult r =
        illinoisRoot([](double mu) { return 2000 + 1000 / mu - 4170; }, 0.1, 0.9, 1e-6, 1.0, 20);
    EXPECT_TRUE(r.converged);
    EXPECT_NEAR(2000 + 1000 / r.x, 4170, 1.0);
    EXPECT_LE(r.evaluations, 12);
}

TEST(RootFinder, NoBracketOrBudgetExhausted) {
    EXPECT_THROW(illinoisRoot([](double x) { return x * x + 1; }, -1, 1, 1e-9, 1e-9, 10),
                 std::exception);
    const RootResult r =
        illinoisRoot([](double x) { return std::exp(x) - 10; }, 0, 10, 1e-12, 1e-12, 4);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.evaluations, 4);
    // The best point so far is returned.
    for (const auto& [x, fx] : r.history) EXPECT_LE(std::abs(r.fx), std::abs(fx));
}

TEST(RootFinder, BatchOneIsTheSerialIllinoisMethodPointForPoint) {
    // The serial Illinois method written out (the algorithm before batches), against batch 1.
    const auto f = [](double x) { return x * x * x - 2 * x - 5; };
    std::vector<double> serial;
    double a = 2, b = 3, fa = f(a), fb = f(b);
    serial = {a, b};
    int side = 0;
    for (int n = 2; n < 12; ++n) {
        const double c = b - fb * (b - a) / (fb - fa), fc = f(c);
        serial.push_back(c);
        if ((fc > 0) == (fb > 0)) {
            b = c;
            fb = fc;
            if (side == -1) fa *= 0.5;
            side = -1;
        } else {
            a = c;
            fa = fc;
            if (side == +1) fb *= 0.5;
            side = +1;
        }
    }
    for (const auto& [lo, hi] : {std::pair{2.0, 3.0}, std::pair{3.0, 2.0}}) {
        const RootResult r = illinoisRoot(f, lo, hi, 0, 0, 12);  // tolerances 0: all 12 evaluations
        ASSERT_EQ(r.history.size(), serial.size());
        EXPECT_EQ(r.rounds, 11);  // the two ends, then one point a round
        for (std::size_t k = 2; k < serial.size(); ++k) EXPECT_EQ(r.history[k].first, serial[k]) << k;
    }
}

TEST(RootFinder, BatchesCutTheRoundsAndKeepEachRoundToTheBatch) {
    const auto f = [](double mu) { return 2000 + 1000 / mu - 4170; };  // root at 1000/2170
    std::vector<std::size_t> sizes;
    const BatchFunction batchF = [&](const std::vector<double>& xs) {
        sizes.push_back(xs.size());
        std::vector<double> v;
        for (double x : xs) v.push_back(f(x));
        return v;
    };
    const RootResult one = batchedRoot(batchF, 0.1, 0.9, 1, 1e-9, 1e-6, 40);
    sizes.clear();
    const RootResult four = batchedRoot(batchF, 0.1, 0.9, 4, 1e-9, 1e-6, 40);
    ASSERT_TRUE(one.converged);
    ASSERT_TRUE(four.converged);
    EXPECT_NEAR(four.x, 1000.0 / 2170.0, 1e-8);
    EXPECT_LT(four.rounds, one.rounds);
    ASSERT_EQ(static_cast<int>(sizes.size()), four.rounds);
    EXPECT_EQ(sizes[0], 2u);  // the bracket's ends
    for (std::size_t k = 1; k < sizes.size(); ++k) EXPECT_LE(sizes[k], 4u) << k;
    EXPECT_EQ(static_cast<int>(four.history.size()), four.evaluations);
}

TEST(RootFinder, TheLastRoundIsCutToTheBudget) {
    // 2 ends + a round of 4 would be 6 evaluations: with a budget of 5 the round is cut to 3.
    const RootResult r =
        batchedRoot([](const std::vector<double>& xs) {
            std::vector<double> v;
            for (double x : xs) v.push_back(std::exp(x) - 10);
            return v;
        }, 0, 10, 4, 1e-12, 1e-12, 5);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.evaluations, 5);
    EXPECT_EQ(r.rounds, 2);
    for (const auto& [x, fx] : r.history) EXPECT_LE(std::abs(r.fx), std::abs(fx));
    EXPECT_THROW(batchedRoot([](const std::vector<double>& xs) { return xs; }, -1, 1, 0, 1e-9, 1e-9, 10),
                 std::exception);  // batch 0
}
