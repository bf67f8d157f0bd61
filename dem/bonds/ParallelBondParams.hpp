#pragma once
// Micro-parameters of the linear parallel bond (Potyondy & Cundall 2004, Int. J. Rock Mech.
// Min. Sci. 41:1329-1364, section 2.2; PFC3D "linear parallel bond" model). SI units.
namespace rockslide::dem {

struct ParallelBondParams {
    double radiusMultiplier = 0.5;      // lambda: bond radius R_bar = lambda * min(RA, RB)
    double normalStiffness = 1.6e10;    // k_bar_n, N/m^3 (stress per displacement)
    double shearStiffness = 1.6e10;     // k_bar_s, N/m^3
    double tensileStrength = 2.0e6;     // sigma_bar_c, Pa
    double shearStrength = 2.0e6;       // tau_bar_c (cohesion c_bar), Pa
    double frictionAngleRad = 0.0;      // phi_bar: tau_c = c_bar + sigma_n tan(phi_bar), sigma_n>0 compressive
};

}  // namespace rockslide::dem
