#pragma once
// Automatic calibration of the bonded-particle micro-parameters against a rock's E, nu and
// UCS, by fixed-point iteration on the laws the bonded-particle model follows (Potyondy &
// Cundall 2004, section 3.2): E scales with the stiffnesses (contact and bond scaled
// together), UCS with the bond strengths (sigma_c = tau_c kept equal), and nu rises with the
// normal-to-shear stiffness ratio (applied to contacts and bonds alike). Each iteration runs a
// full UcsTest and rescales; it stops when all three are within the tolerance.
#include <functional>
#include <vector>

#include "dem/calibration/UcsTest.hpp"

namespace rockslide::dem {

struct UcsTargets {
    double youngsModulus = 71.70e9;  // Pa (the Wenjiagou limestone, Table 2)
    double poissonRatio = 0.21;
    double ucs = 168.0e6;            // Pa
    double tolerance = 0.05;         // relative, on each of the three
    int maxIterations = 10;
};

struct UcsIteration {
    UcsSetup setup;
    UcsResult result;
    bool withinTolerance = false;
};

class UcsCalibration {
public:
    UcsCalibration(UcsSetup start, UcsTargets targets);
    // Runs until converged or out of iterations; `onIteration` (optional) sees each one.
    // The last entry is the best (smallest worst relative error) iteration.
    std::vector<UcsIteration> run(const std::function<void(const UcsIteration&)>& onIteration = {}) const;
    static double worstError(const UcsResult& r, const UcsTargets& t);

private:
    UcsSetup m_start;
    UcsTargets m_targets;
};

}  // namespace rockslide::dem
