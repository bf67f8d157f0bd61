#pragma once
// A strain-controlled uniaxial compression test of a bonded-sphere cylinder (Potyondy &
// Cundall 2004, section 3: the calibration of a bonded-particle model against E, nu and UCS).
// The cylinder is packed with SourcePacker, every touching pair bonded; the spheres within one
// mean diameter of the ends form the platens: they are made practically rigid (a huge density)
// and driven at constant opposite axial speeds, so the bonds see the same motion as the
// contacts. No gravity; PFC's local damping (0.7) as in P&C's quasi-static tests.
// Axial stress = platen reaction / (pi R^2); axial strain = platen approach / H; lateral
// strain from the mean radial position of the spheres on the mantle at mid-height. E is the
// secant slope between 20 % and 50 % of the peak stress, nu = -eps_lat / eps_ax over the same
// range, UCS = the peak.
#include <cstdint>
#include <vector>

#include "dem/bonds/ParallelBondParams.hpp"

namespace rockslide::dem {

struct UcsSetup {
    double height = 4.0;      // m
    double diameter = 2.0;    // m
    int particles = 2145;
    double radiusRatio = 1.66;
    std::uint64_t seed = 1;
    double density = 2720.0;  // kg/m^3
    // Micro-parameters (Table 1 by default: contact kn = ks = 2e8 N/m, mu 0.35; parallel bonds
    // kn_bar = ks_bar = 1.6e10 N/m^3, lambda 0.5, strengths 20 MPa).
    double contactNormalStiffness = 2e8;  // N/m
    double contactShearStiffness = 2e8;   // N/m
    double friction = 0.35;
    ParallelBondParams bond{0.5, 1.6e10, 1.6e10, 2e7, 2e7, 0.0};
    double localDamping = 0.7;
    // Platen speed as a fraction of the estimated bar wave speed per step count: the loading
    // strain rate is strainRatePerCrossing / (H / c), i.e. strain per wave crossing time.
    double strainPerCrossing = 1e-4;
    double maxStrain = 0.05;        // stop (no failure) beyond this axial strain
    double postPeakDrop = 0.3;      // stop once the stress has fallen this far below the peak
    int threads = 1;
};

struct UcsResult {
    double youngsModulus = 0.0;  // Pa
    double poissonRatio = 0.0;
    double ucs = 0.0;            // Pa
    double strainAtPeak = 0.0;
    std::size_t bonds = 0, bondsBroken = 0;
    double porosity = 0.0;
    std::int64_t steps = 0;
    std::vector<double> strain, stress, lateralStrain;  // the curve
};

class UcsTest {
public:
    explicit UcsTest(UcsSetup setup);
    UcsResult run() const;  // throws SimulationError if the curve has no usable linear range

private:
    UcsSetup m_setup;
};

}  // namespace rockslide::dem
