#pragma once
// Damping sub-model: viscous dashpots on the normal and tangential relative velocity (LAMMPS
// gran_sub_mod_damping "viscoelastic"/"tsuji"; MercuryDPM LinearViscoelasticNormalSpecies'
// dissipation). The coefficient of one dashpot
//   c = cSqrt sqrt(m* k) + cMass m*        (N s/m)
// with k the stiffness of its spring (normal: kn or the Hertz tangent S_n; tangential: k_t),
// from one of the ContactLaw's damping forms:
//   Restitution e  linear: cSqrt = 2 beta, beta = -ln e / sqrt(pi^2 + ln^2 e) (exact for a
//                  linear spring-dashpot: Tsuji et al. 1992; Chung & Ooi 2011 sec. 2);
//                  Hertz: cSqrt solved at set-up so a head-on impact of the Tsuji-form dashpot
//                  rebounds at e (velocity independent for this form; hertzDampingForRestitution)
//   MassProportional  cMass = dampingRate (LIGGGHTS hooke/stiffness gamma, LAMMPS gamma_n)
// The tangential dashpot takes the same coefficients when ContactLaw::shearDamping is set;
// it acts only while the contact sticks. Energy: it stores none; it dissipates c v^2 dt per
// step (the kernels' damping tally).
#include <cmath>

#include "dem/ContactLaw.hpp"
#include "dem/contact/CompiledLaw.hpp"
#include "dem/contact/SubModelSupport.hpp"

namespace rockslide::dem::contact {

struct DampingViscous {
    static void validate(const ContactLaw& law) {
        if (law.damping == DampingModel::Restitution && !(law.restitution > 0.0 && law.restitution <= 1.0))
            failLaw("restitution", "must be in (0, 1]", "set 0 < e <= 1");
        if (law.damping == DampingModel::MassProportional &&
            !(std::isfinite(law.dampingRate) && law.dampingRate >= 0.0))
            failLaw("damping_rate_per_s", "must be >= 0", "set a mass-proportional rate >= 0");
    }
    // Fills cSqrtN, cMassN, cSqrtT, cMassT (DampingViscous.cpp).
    static void compile(const ContactLaw& law, CompiledLaw& c);
    // The dashpot coefficient for a spring of stiffness k between effective mass meff.
    [[gnu::always_inline]] static double coefficient(double cSqrt, double cMass, double meff, double k) {
        const double root = cSqrt * std::sqrt(meff * k);
        return (cSqrt != 0.0 ? root : 0.0) + cMass * meff;
    }
};

}  // namespace rockslide::dem::contact
