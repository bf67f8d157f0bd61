// DampingViscous's coefficients from a ContactLaw; Hertz damping calibrated to a restitution.
#include "dem/contact/DampingViscous.hpp"

#include <map>
#include <mutex>
#include <numbers>

#include "dem/detail/SimulationImpl.hpp"

namespace rockslide::dem {
namespace detail {

// Head-on impact of the damped Hertz oscillator in units m* = 1, K = 4/3 E* sqrt(R*) = 1,
// v0 = 1:  y'' = -y^(3/2) - cSqrt sqrt(3/2) y^(1/4) y'  (S_n = 3/2 K y^(1/2)).
// With this Tsuji-type dashpot (Tsuji et al. 1992) the restitution does not depend on the
// impact speed, so one integration gives e(cSqrt) for all impacts. RK4, end of contact at
// y = 0 found by linear interpolation.
double hertzRestitution(double cSqrt) {
    const double c = cSqrt * std::sqrt(1.5);
    auto acc = [c](double y, double v) {
        const double yp = y > 0.0 ? y : 0.0;
        return -yp * std::sqrt(yp) - c * std::sqrt(std::sqrt(yp)) * v;
    };
    double y = 0.0, v = 1.0;
    const double h = 5e-5;
    for (int step = 0; step < 4000000; ++step) {
        const double k1y = v, k1v = acc(y, v);
        const double k2y = v + 0.5 * h * k1v, k2v = acc(y + 0.5 * h * k1y, v + 0.5 * h * k1v);
        const double k3y = v + 0.5 * h * k2v, k3v = acc(y + 0.5 * h * k2y, v + 0.5 * h * k2v);
        const double k4y = v + h * k3v, k4v = acc(y + h * k3y, v + h * k3v);
        const double yn = y + h / 6.0 * (k1y + 2 * k2y + 2 * k3y + k4y);
        const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
        if (step > 0 && yn <= 0.0) {
            const double s = y / (y - yn);
            return -(v + s * (vn - v));
        }
        if (vn > -1e-12 && yn < 1e-12 && step > 10) return 0.0;  // no rebound
        y = yn;
        v = vn;
    }
    return 0.0;
}

double hertzDampingForRestitution(double e) {
    static std::mutex mutex;
    static std::map<double, double> cache;
    std::lock_guard lock(mutex);
    if (auto it = cache.find(e); it != cache.end()) return it->second;
    double lo = 0.0, hi = 0.5;
    while (hertzRestitution(hi) > e && hi < 1e3) hi *= 2.0;
    for (int it = 0; it < 60 && hi - lo > 1e-10 * hi; ++it) {
        const double mid = 0.5 * (lo + hi);
        (hertzRestitution(mid) > e ? lo : hi) = mid;
    }
    const double c = 0.5 * (lo + hi);
    cache[e] = c;
    return c;
}

}  // namespace detail

void contact::DampingViscous::compile(const ContactLaw& law, CompiledLaw& c) {
    double cs = 0.0, cm = 0.0;
    switch (law.damping) {
    case DampingModel::None:
        break;
    case DampingModel::Restitution:
        if (law.restitution < 1.0) {
            if (law.normal == NormalModel::Hertz) {
                cs = detail::hertzDampingForRestitution(law.restitution);
            } else {
                // Linear spring-dashpot: e = exp(-beta pi / sqrt(1 - beta^2)), so
                // beta = -ln e / sqrt(pi^2 + ln^2 e); c = 2 beta sqrt(m* k).
                const double le = std::log(law.restitution);
                cs = 2.0 * (-le) / std::sqrt(std::numbers::pi * std::numbers::pi + le * le);
            }
        }
        break;
    case DampingModel::MassProportional:
        cm = law.dampingRate;
        break;
    }
    c.cSqrtN = cs;
    c.cMassN = cm;
    c.cSqrtT = law.shearDamping ? cs : 0.0;
    c.cMassT = law.shearDamping ? cm : 0.0;
}

}  // namespace rockslide::dem
