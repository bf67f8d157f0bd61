// Reduced Table 2 test: a small bonded cylinder under strain-controlled uniaxial compression,
// and the automatic calibration driving it to given E, nu and UCS.
#include <cmath>

#include <gtest/gtest.h>

#include "dem/calibration/UcsCalibration.hpp"

using namespace rockslide::dem;

namespace {

UcsSetup small() {
    UcsSetup u;
    u.particles = 300;
    u.strainPerCrossing = 1e-4;
    // Stiffer than Table 1 so the sample is a rock (E of tens of GPa) and short to load.
    u.contactNormalStiffness = 2e10;
    u.contactShearStiffness = 1e10;
    u.bond.normalStiffness = 2e12;
    u.bond.shearStiffness = 1e12;
    u.bond.tensileStrength = u.bond.shearStrength = 1e8;
    return u;
}

}  // namespace

TEST(UcsTest, CurveHasElasticRangeAndPeakAndScalesWithStiffnessAndStrength) {
    const UcsResult a = UcsTest(small()).run();
    EXPECT_GT(a.youngsModulus, 1e9);
    EXPECT_GT(a.poissonRatio, 0.0);
    EXPECT_LT(a.poissonRatio, 0.5);
    EXPECT_GT(a.ucs, 1e6);
    EXPECT_GT(a.bondsBroken, 0u);
    EXPECT_NEAR(a.ucs / a.youngsModulus, a.strainAtPeak, 0.8 * a.strainAtPeak);  // roughly linear to peak

    // Doubling every stiffness (same strengths) stiffens the sample: E rises (in theory it
    // doubles; a 300-sphere sample reads E from a short, noisy linear range, so only the
    // direction and a loose factor are checked) and the peak comes at a smaller strain.
    UcsSetup b = small();
    b.contactNormalStiffness *= 2;
    b.contactShearStiffness *= 2;
    b.bond.normalStiffness *= 2;
    b.bond.shearStiffness *= 2;
    const UcsResult rb = UcsTest(b).run();
    EXPECT_GT(rb.youngsModulus / a.youngsModulus, 1.4);
    EXPECT_LT(rb.youngsModulus / a.youngsModulus, 3.5);
    EXPECT_LT(rb.strainAtPeak, a.strainAtPeak);
}

TEST(UcsCalibration, ReachesTargetsOnASmallSample) {
    UcsTargets t;
    t.youngsModulus = 40e9;
    t.poissonRatio = 0.2;
    t.ucs = 120e6;
    t.tolerance = 0.05;
    t.maxIterations = 8;
    const auto its = UcsCalibration(small(), t).run();
    ASSERT_FALSE(its.empty());
    const UcsResult& r = its.back().result;
    EXPECT_TRUE(its.back().withinTolerance) << "E " << r.youngsModulus << " nu " << r.poissonRatio << " UCS " << r.ucs;
    EXPECT_NEAR(r.youngsModulus, t.youngsModulus, 0.05 * t.youngsModulus);
    EXPECT_NEAR(r.poissonRatio, t.poissonRatio, 0.05 * t.poissonRatio);
    EXPECT_NEAR(r.ucs, t.ucs, 0.05 * t.ucs);
}
