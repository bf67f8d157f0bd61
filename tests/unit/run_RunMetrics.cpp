// The run metrics' single definitions: the front's 99th percentile of chainage, the parts'
// 95th-percentile speeds and a part's stop time (95 % of its particles below the stop speed
// from the sample after the last one, after its release, at which they were not).
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "run/RunMetrics.hpp"

using namespace rockslide;

TEST(RunMetrics, RankQuantileIsTheValueOfRankFloorQTimesNMinusOne) {
    std::vector<double> v;
    for (int i = 100; i >= 0; --i) v.push_back(i);  // 0..100, descending
    EXPECT_EQ(rankQuantile(v, 0.99), 99.0);
    EXPECT_EQ(rankQuantile(v, 0.95), 95.0);
    std::vector<double> ten{9, 8, 7, 6, 5, 4, 3, 2, 1, 0};
    EXPECT_EQ(rankQuantile(ten, 0.95), 8.0);  // floor(0.95 * 9) = 8
    std::vector<double> none;
    EXPECT_TRUE(std::isnan(rankQuantile(none, 0.5)));
}

TEST(RunMetrics, FrontIsThe99thPercentileOfChainageAndRunsPastThePathEnd) {
    const Polyline path({{0.0, 0.0}, {100.0, 0.0}});
    std::vector<dem::Vec3> x;
    for (int i = 0; i < 200; ++i) x.emplace_back(i, 5.0, 0.0);  // 0..199 m along x
    // rank floor(0.99 * 199) = 197: past the polyline's end, not capped at 100 m.
    EXPECT_DOUBLE_EQ(frontPosition(x, path), 197.0);
    x.emplace_back(1e6, 0.0, 0.0);  // one stray particle far ahead does not lead
    EXPECT_DOUBLE_EQ(frontPosition(x, path), 198.0);
    EXPECT_TRUE(std::isnan(frontPosition(x, Polyline())));
}

TEST(RunMetrics, PartSpeedP95PerPart) {
    std::vector<double> speed;
    std::vector<std::int32_t> part;
    for (int i = 0; i < 21; ++i) {
        speed.push_back(i);
        part.push_back(1);
        speed.push_back(100.0 + i);
        part.push_back(3);
    }
    const auto q = partSpeedP95(speed, part, 3);
    ASSERT_EQ(q.size(), 3u);
    EXPECT_EQ(q[0], 19.0);   // floor(0.95 * 20) = 19
    EXPECT_EQ(q[1], 0.0);    // no particles in part II
    EXPECT_EQ(q[2], 119.0);
    // Four parts: the fourth empty; one part: all particles together.
    const auto four = partSpeedP95(speed, part, 4);
    ASSERT_EQ(four.size(), 4u);
    EXPECT_EQ(four[2], 119.0);
    EXPECT_EQ(four[3], 0.0);
    std::vector<std::int32_t> one(part.size(), 1);
    const auto all = partSpeedP95(speed, one, 1);
    ASSERT_EQ(all.size(), 1u);
    EXPECT_EQ(all[0], 117.0);  // 42 values 0..20, 100..120: rank floor(0.95 * 41) = 38 -> 117
    part.pop_back();
    EXPECT_THROW(partSpeedP95(speed, part, 3), std::exception);
}

TEST(RunMetrics, SourcePartCountIsTheLargestIdWithoutGaps) {
    EXPECT_EQ(sourcePartCount(std::vector<std::int32_t>{1, 1, 1}), 1);
    EXPECT_EQ(sourcePartCount(std::vector<std::int32_t>{2, 4, 1, 3, 4}), 4);
    EXPECT_THROW(sourcePartCount(std::vector<std::int32_t>{1, 3}), std::exception);  // no part 2
    EXPECT_THROW(sourcePartCount(std::vector<std::int32_t>{0, 1}), std::exception);
}

TEST(RunMetrics, PartStopTimeOfOneAndOfFourParts) {
    // One part moving until t = 4; four parts (T x 4), each stopping one sample later than the
    // one before, the fourth never released.
    std::vector<double> t, one, four;
    for (int k = 0; k < 10; ++k) {
        t.push_back(k);
        one.push_back(k < 4 ? 3.0 : 0.0);
        for (int p = 0; p < 4; ++p) four.push_back(p < 3 && k < 2 + p ? 1.0 : 0.0);
    }
    EXPECT_DOUBLE_EQ(partStopTime(t, one, 1, 0.0, 0.5), 4.0);
    EXPECT_THROW(partStopTime(t, one, 2, 0.0, 0.5), std::exception);
    EXPECT_DOUBLE_EQ(partStopTime(t, four, 1, 0.0, 0.5), 2.0);
    EXPECT_DOUBLE_EQ(partStopTime(t, four, 2, 0.0, 0.5), 3.0);
    EXPECT_DOUBLE_EQ(partStopTime(t, four, 3, 0.0, 0.5), 4.0);
    EXPECT_TRUE(std::isnan(partStopTime(t, four, 4, 20.0, 0.5)));
    EXPECT_THROW(partStopTime(t, four, 5, 0.0, 0.5), std::exception);
}

TEST(RunMetrics, PartStopTimeIgnoresAKnockShorterThanHalfTheFilterWindow) {
    // Samples every 0.1 s for 20 s: the p95 falls steadily from 2 m/s through 0.5 m/s at 4 s and
    // rests at 0.01 m/s; at 10 s a knock lifts it to 3 m/s for `knock` samples.
    const auto stopWith = [](int knock) {
        std::vector<double> t, p95;
        for (int k = 0; k <= 200; ++k) {
            t.push_back(k / 10.0);
            const double steady = std::max(0.01, 2.0 - 0.375 * t.back());
            p95.push_back(k >= 100 && k < 100 + knock ? 3.0 : steady);
        }
        return partStopTime(t, p95, 1, 0.0, 0.5);
    };
    // No knock: the sample after the last at or above 0.5 m/s (2 - 0.375 t = 0.5 at t = 4 s), as
    // without a filter (a median of a monotone run is its centre).
    EXPECT_NEAR(stopWith(0), 4.1, 1e-9);
    // One, three and five samples (0.1-0.5 s) of knock are a minority of the 11-sample window.
    EXPECT_NEAR(stopWith(1), 4.1, 1e-9);
    EXPECT_NEAR(stopWith(3), 4.1, 1e-9);
    EXPECT_NEAR(stopWith(5), 4.1, 1e-9);
    // Six samples (0.6 s) are the window's majority at the knock's centre: the part moved again.
    EXPECT_GT(stopWith(6), 10.0);
    EXPECT_NEAR(stopWith(8), 10.8, 1e-9);  // knocked 10.0-10.7: 6 or more of the 11 from 10.0 to 10.7
}

TEST(RunMetrics, PartStopTime) {
    // Samples every 1 s, t = 0..9; part I moves (p95 2 m/s) until t = 5, part II is released at
    // 3 s and is still moving at the end, part III is released at 20 s (after the end).
    std::vector<double> t, p95;
    for (int k = 0; k < 10; ++k) {
        t.push_back(k);
        p95.insert(p95.end(), {k < 5 ? 2.0 : 0.1, k >= 3 ? 1.0 : 0.0, 0.0});
    }
    EXPECT_DOUBLE_EQ(partStopTime(t, p95, 1, 0.0, 0.5), 5.0);
    EXPECT_TRUE(std::isnan(partStopTime(t, p95, 2, 3.0, 0.5)));   // still moving
    EXPECT_TRUE(std::isnan(partStopTime(t, p95, 2, 3.0, 1.5)));   // never moved after its release
    EXPECT_TRUE(std::isnan(partStopTime(t, p95, 3, 20.0, 0.5)));  // never released
    // Motion before the release does not count: part I released at 4.5 s has not moved since.
    EXPECT_TRUE(std::isnan(partStopTime(t, p95, 1, 4.5, 0.5)));
    EXPECT_DOUBLE_EQ(partStopTime(t, p95, 1, 3.5, 0.5), 5.0);
    // Threshold is strict: a p95 speed equal to the stop speed is still moving.
    p95[9 * 3 + 0] = 0.5;
    EXPECT_TRUE(std::isnan(partStopTime(t, p95, 1, 0.0, 0.5)));
    EXPECT_THROW(partStopTime(t, p95, 4, 0.0, 0.5), std::exception);
    p95.pop_back();
    EXPECT_THROW(partStopTime(t, p95, 1, 0.0, 0.5), std::exception);
}
