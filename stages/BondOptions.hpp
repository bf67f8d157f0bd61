#pragma once
// The parallel-bond options (pb_radius_multiplier, pb_normal_stiffness_n_per_m3,
// pb_shear_stiffness_n_per_m3, pb_tensile_strength_pa, pb_shear_strength_pa) that simulate and
// calibrate.ucs both declare (each with its own defaults and help), read in one place.
#include "dem/bonds/ParallelBondParams.hpp"
#include "pipeline/Options.hpp"

namespace rockslide {

// Sets the five bond parameters of `bond` from the stage's options; the others are kept.
void readParallelBondOptions(const Options& options, dem::ParallelBondParams& bond);

}  // namespace rockslide
