#pragma once
// Tangential sub-model: an incremental shear spring with history, capped at the Coulomb
// limit (PFC linear contact; Cundall & Strack 1979; LAMMPS gran_sub_mod_tangential
// "linear_history", "mindlin"):
//   force     Fs <- rotate(Fs) - k_t v_t dt; if |Fs| > mu |Fn|: Fs = mu |Fn| Fs / |Fs| (sliding,
//             no dashpot), else Ft = Fs - c_t v_t (sticking)
//   energy    1/2 |Fs|^2 / k_t stored in the spring (J); k_t from the normal model
//   friction  dissipated while sliding: D = -Ft.v_t dt - (|Fs'|^2 - |Fs|^2) / (2 k_t)
//   timestep  none of its own (k_t is the normal model's)
// Parameters: ContactLaw::friction mu (>= 0). A contact may carry its own mu (a wall
// triangle's friction from a friction map): the kernels pass it in, mu = law's otherwise.
//
// historyShear<T> is the spring for any tangential model T whose limit is
// T::coefficient(law, mu, |v_t|^2) |Fn| (this one: mu, independent of the slip speed).
#include <cmath>

#include "dem/ContactLaw.hpp"
#include "dem/contact/CompiledLaw.hpp"
#include "dem/contact/SubModelSupport.hpp"

namespace rockslide::dem::contact {

struct TangentialCoulomb {
    static constexpr TangentialModel kId = TangentialModel::Coulomb;
    static constexpr const char* kName = "coulomb";

    static void validate(const ContactLaw& law) {
        if (!(std::isfinite(law.friction) && law.friction >= 0.0))
            failLaw("friction", "must be >= 0", "set a Coulomb coefficient >= 0");
    }
    static void compile(const ContactLaw& law, CompiledLaw& c) { c.mu = law.friction; }
    // The friction coefficient of a contact of static coefficient mu at slip speed^2 vt2.
    [[gnu::always_inline]] static double coefficient(const CompiledLaw& /*law*/, double mu, double /*vt2*/) {
        return mu;
    }
    // Stored in the shear spring.
    static double energy(double shear2, double kt) { return kt > 0.0 ? 0.5 * shear2 / kt : 0.0; }
};

// The tangential force of one contact and what goes with it.
struct TangentialForce {
    double ftx, fty, ftz;  // tangential force on i
    double sx, sy, sz;     // updated shear history
    double slideWork, springCap;   // as ContactOut's (detail/ContactKernel.hpp); 0 when sticking
    bool slide;            // at the limit (the tangential dashpot is off)
};

// The shear spring with history (above), capped at T::coefficient(law, mu, |v_t|^2) |fn|.
// n unit normal, v_t the tangential relative velocity, s the history, kt its stiffness, ct the
// tangential dashpot. Branch-free (both sides computed, one selected) for SIMD lanes.
template <class T>
[[gnu::always_inline]] inline TangentialForce historyShear(const CompiledLaw& law, double mu, double nx, double ny,
                                                          double nz, double vtx, double vty, double vtz, double vt2,
                                                          double sx, double sy, double sz, double fn, double kt,
                                                          double ct, double dt) {
    // Keep the shear force in the current tangent plane (rigid rotation of the contact):
    // remove its normal part and restore its length.
    const double fs2 = sx * sx + sy * sy + sz * sz;
    const double fsn = sx * nx + sy * ny + sz * nz;
    const bool rotate = (fs2 > 0.0) & (fsn != 0.0);
    const double p2 = fs2 - fsn * fsn;  // |fs - (fs.n) n|^2 for a unit n
    const bool rescale = rotate & (p2 > 0.0);
    const double scale = std::sqrt(fs2 / p2);
    const double rx = sx - fsn * nx, ry = sy - fsn * ny, rz = sz - fsn * nz;
    const double qx = rx * scale, qy = ry * scale, qz = rz * scale;
    sx = rescale ? qx : (rotate ? rx : sx);
    sy = rescale ? qy : (rotate ? ry : sy);
    sz = rescale ? qz : (rotate ? rz : sz);
    const double ktdt = kt * dt;
    sx -= ktdt * vtx;
    sy -= ktdt * vty;
    sz -= ktdt * vtz;
    const double lim = T::coefficient(law, mu, vt2) * std::abs(fn);
    const double fsn2 = sx * sx + sy * sy + sz * sz;
    TangentialForce o;
    o.slide = fsn2 > lim * lim;
    // Sliding: Fs = lim Fs/|Fs|; friction dissipates the work of the tangential force on the
    // relative motion less what the shear spring stored.
    const double cut = lim / std::sqrt(fsn2);
    const double gx = sx * cut, gy = sy * cut, gz = sz * cut;
    // Sticking: Ft = Fs - c_t v_t.
    const double hx = sx - ct * vtx, hy = sy - ct * vty, hz = sz - ct * vtz;
    o.ftx = o.slide ? gx : hx;
    o.fty = o.slide ? gy : hy;
    o.ftz = o.slide ? gz : hz;
    o.sx = o.slide ? gx : sx;
    o.sy = o.slide ? gy : sy;
    o.sz = o.slide ? gz : sz;
    const double work = (gx * vtx + gy * vty + gz * vtz) * dt;
    const double stored = (lim * lim - fs2) / (2.0 * kt);
    o.slideWork = o.slide ? work : 0.0;
    o.springCap = (o.slide & (kt > 0.0)) ? stored : 0.0;
    return o;
}

}  // namespace rockslide::dem::contact
