#pragma once
// A contact law between two materials (the parameters: MercuryDPM's "species"), composed as
// LAMMPS/LIGGGHTS granular sub-models: a normal model (linear spring or Hertz), a tangential
// model (incremental spring with a Coulomb limit mu |Fn|, or velocity-weakening friction;
// Mindlin no-slip stiffness for Hertz), viscous damping and rolling resistance. Each sub-model
// is one file of dem/contact/ with its checks, force, energy and timestep bound; the
// registration lists are dem/contact/SubModels.hpp. The engine picks the composed kernel once
// per batch of contacts (a switch outside the contact loop), never a virtual call per contact.
#include <cstdint>
#include <limits>

namespace rockslide::dem {

enum class NormalModel : std::uint8_t {
    Linear,  // Fn = kn delta (PFC linear model)
    Hertz    // Fn = 4/3 E* sqrt(R* delta) delta (Hertz 1882; Johnson 1985 eq. 4.22)
};

enum class TangentialModel : std::uint8_t {
    Coulomb,           // |Ft| <= mu |Fn| (dem/contact/TangentialCoulomb.hpp)
    VelocityWeakening  // |Ft| <= mu(U) |Fn|, Lucas et al. 2014 (dem/contact/TangentialVelocityWeakening.hpp)
};

enum class DampingModel : std::uint8_t {
    None,
    // Coefficient of restitution e, normal and tangential dashpots.
    //  Linear: c = 2 beta sqrt(m* k), beta = -ln e / sqrt(pi^2 + ln^2 e) (exact for a linear
    //  spring-dashpot: Tsuji et al. 1992, Chung & Ooi 2011 sec. 2).
    //  Hertz: c = 2 beta' sqrt(5/6) sqrt(m* S_n), S_n = 2 E* sqrt(R* delta) (Tsuji et al. 1992
    //  form as in LIGGGHTS/Antypov & Elliott 2011); beta' is solved numerically at set-up so the
    //  restitution of a head-on Hertz impact equals e (velocity independent for this form).
    Restitution,
    MassProportional,  // c = dampingRate * m* (LIGGGHTS hooke/stiffness gamma, LAMMPS gamma_n)
};

struct ContactLaw {
    NormalModel normal = NormalModel::Linear;
    // Linear model
    double normalStiffness = 0.0;  // kn, N/m
    double shearStiffness = 0.0;   // ks, N/m
    // Hertz-Mindlin model: effective moduli of the pair (see hertzMindlin()).
    double effectiveYoungs = 0.0;  // E* = 1 / ((1-nu1^2)/E1 + (1-nu2^2)/E2), Pa
    double effectiveShear = 0.0;   // G* = 1 / (2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2), Pa
    double poissonRatio = 0.25;    // for the Rayleigh critical timestep only
    TangentialModel tangential = TangentialModel::Coulomb;
    double friction = 0.0;         // Coulomb mu (|Ft| <= mu |Fn|); mu_s of velocity weakening
    // Velocity weakening (TangentialModel::VelocityWeakening): mu(U) = mu_w + (mu_s - mu_w) /
    // (1 + U / U_w), U the slip speed (Lucas, Mangeney & Ampuero 2014, Nat. Commun. 5:3417).
    double weakFriction = 0.0;     // mu_w, 0 <= mu_w <= friction
    double weakeningSpeed = 0.0;   // U_w, m/s, > 0
    DampingModel damping = DampingModel::None;
    double restitution = 1.0;      // e in (0, 1]
    double dampingRate = 0.0;      // 1/s
    bool shearDamping = true;      // tangential dashpot as well (same ratio / rate)
    // Rolling resistance coefficient mu_r (dimensionless, >= 0; 0 = free rolling): a torque
    // M = -mu_r R* |Fn| w_roll / |w_roll| opposing the relative rolling (the constant
    // directional torque model, "type A" of Ai, Chen, Rotter & Ooi 2011, Powder Technol. 206,
    // 269), R* = r_i r_j / (r_i + r_j) for two spheres, r for a sphere on a wall. A sphere on
    // an incline stays at rest while tan(theta) < mu_r; one rolling on a plane decelerates at
    // 5/7 mu_r g.
    double rollingFriction = 0.0;

    // PFC linear: kn, ks, mu, restitution e (1 = no damping).
    static ContactLaw linear(double kn, double ks, double mu, double e = 1.0);
    // Hertz-Mindlin from each side's E (Pa) and nu. A rigid wall: E2 = infinity.
    static ContactLaw hertzMindlin(double e1, double nu1, double e2, double nu2, double mu,
                                   double restitution = 1.0);
    // This law with velocity-weakening friction: mu_s = friction, mu_w, U_w (m/s).
    ContactLaw withVelocityWeakening(double muWeak, double weakeningSpeedMPerS) const;
    // Throws dem::ParameterError (field "contact_law.<field>") if a coefficient is out of range.
    void validate() const;
};

}  // namespace rockslide::dem
