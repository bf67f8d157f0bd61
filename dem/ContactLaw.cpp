#include "dem/ContactLaw.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "pipeline/Errors.hpp"

namespace rockslide::dem {

ContactLaw ContactLaw::linear(double kn, double ks, double mu, double e) {
    ContactLaw law;
    law.normal = NormalModel::Linear;
    law.normalStiffness = kn;
    law.shearStiffness = ks;
    law.friction = mu;
    law.restitution = e;
    law.damping = e < 1.0 ? DampingModel::Restitution : DampingModel::None;
    return law;
}

ContactLaw ContactLaw::hertzMindlin(double e1, double nu1, double e2, double nu2, double mu,
                                    double restitution) {
    // Effective moduli for two elastic spheres (Johnson 1985, eq. 4.22; Mindlin 1949):
    // 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2, 1/G* = 2(2-nu1)(1+nu1)/E1 + 2(2-nu2)(1+nu2)/E2.
    // A rigid side (E = inf) contributes nothing.
    auto inv = [](double e) { return std::isinf(e) ? 0.0 : 1.0 / e; };
    ContactLaw law;
    law.normal = NormalModel::Hertz;
    law.effectiveYoungs = 1.0 / ((1.0 - nu1 * nu1) * inv(e1) + (1.0 - nu2 * nu2) * inv(e2));
    law.effectiveShear =
        1.0 / (2.0 * (2.0 - nu1) * (1.0 + nu1) * inv(e1) + 2.0 * (2.0 - nu2) * (1.0 + nu2) * inv(e2));
    law.poissonRatio = nu1;
    law.friction = mu;
    law.restitution = restitution;
    law.damping = restitution < 1.0 ? DampingModel::Restitution : DampingModel::None;
    return law;
}

void ContactLaw::validate() const {
    auto fail = [](const std::string& key, const std::string& msg, const std::string& fix) {
        throw ConfigError("", "contact_law." + key, msg, fix);
    };
    auto finitePositive = [](double v) { return std::isfinite(v) && v > 0.0; };
    if (normal == NormalModel::Linear) {
        if (!finitePositive(normalStiffness))
            fail("normal_stiffness_n_per_m", "must be a positive finite stiffness", "set kn > 0");
        if (!(std::isfinite(shearStiffness) && shearStiffness >= 0.0))
            fail("shear_stiffness_n_per_m", "must be >= 0", "set ks >= 0");
    } else {
        if (!finitePositive(effectiveYoungs))
            fail("youngs_modulus_pa", "effective Young's modulus must be positive", "set E > 0");
        if (!finitePositive(effectiveShear))
            fail("poisson_ratio", "effective shear modulus must be positive", "set -1 < nu < 0.5");
    }
    if (!(std::isfinite(friction) && friction >= 0.0))
        fail("friction", "must be >= 0", "set a Coulomb coefficient >= 0");
    if (!(std::isfinite(rollingFriction) && rollingFriction >= 0.0))
        fail("rolling_friction", "must be >= 0", "set a rolling resistance coefficient >= 0 (0 = free rolling)");
    if (damping == DampingModel::Restitution && !(restitution > 0.0 && restitution <= 1.0))
        fail("restitution", "must be in (0, 1]", "set 0 < e <= 1");
    if (damping == DampingModel::DampingRatio && !(std::isfinite(dampingRatio) && dampingRatio >= 0.0))
        fail("damping_ratio", "must be >= 0", "set a critical damping ratio >= 0");
    if (damping == DampingModel::DampingRatio && normal == NormalModel::Hertz)
        fail("damping_ratio", "a damping ratio is defined for the linear model only",
             "use restitution for Hertz-Mindlin");
    if (damping == DampingModel::MassProportional && !(std::isfinite(dampingRate) && dampingRate >= 0.0))
        fail("damping_rate_per_s", "must be >= 0", "set a mass-proportional rate >= 0");
}

}  // namespace rockslide::dem
