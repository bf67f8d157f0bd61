#include "stages/BondOptions.hpp"

namespace rockslide {

void readParallelBondOptions(const Options& o, dem::ParallelBondParams& bond) {
    bond.radiusMultiplier = o.number("pb_radius_multiplier");
    bond.normalStiffness = o.number("pb_normal_stiffness_n_per_m3");
    bond.shearStiffness = o.number("pb_shear_stiffness_n_per_m3");
    bond.tensileStrength = o.number("pb_tensile_strength_pa");
    bond.shearStrength = o.number("pb_shear_strength_pa");
}

}  // namespace rockslide
