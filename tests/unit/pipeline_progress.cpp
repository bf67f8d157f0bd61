#include <gtest/gtest.h>

#include "pipeline/Progress.hpp"

using namespace rockslide;

namespace {
int countLines(const std::string& s) {
    int n = 0;
    for (char c : s) n += c == '\n';
    return n;
}
}  // namespace

TEST(Progress, LinesModePrintsAtTenPercentStepsWithRateAndEta) {
    Progress p("simulate", Progress::Mode::Lines);
    testing::internal::CaptureStderr();
    p.begin("motion", 115.0, "s simulated");
    for (int i = 0; i <= 1150; ++i) p.update(i * 0.1, "v_max 10 m/s");
    p.end();
    const std::string out = testing::internal::GetCapturedStderr();
    // begin + one line per decile (0..10) + end
    EXPECT_EQ(countLines(out), 1 + 11 + 1) << out;
    EXPECT_NE(out.find("[simulate] motion"), std::string::npos);
    EXPECT_NE(out.find("ETA"), std::string::npos);
    EXPECT_NE(out.find("s simulated/s"), std::string::npos);
    EXPECT_NE(out.find("v_max 10 m/s"), std::string::npos);
}

TEST(Progress, QuietModePrintsOnlyStartAndEnd) {
    Progress p("simulate", Progress::Mode::Quiet);
    testing::internal::CaptureStderr();
    p.begin("motion", 10.0, "s");
    for (int i = 0; i <= 100; ++i) p.update(i * 0.1);
    p.end("done");
    EXPECT_EQ(countLines(testing::internal::GetCapturedStderr()), 2);
}
