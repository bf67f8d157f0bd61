#include "dem/calibration/UcsTest.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "dem/Simulation.hpp"
#include "dem/bonds/ParallelBondModule.hpp"
#include "dem/source/SourcePacker.hpp"
#include "dem/Errors.hpp"

namespace rockslide::dem {

namespace {

constexpr double kPi = std::numbers::pi;

// Least-squares slope of y against x.
double slope(const std::vector<double>& x, const std::vector<double>& y) {
    const double n = static_cast<double>(x.size());
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sx += x[i];
        sy += y[i];
        sxx += x[i] * x[i];
        sxy += x[i] * y[i];
    }
    const double den = n * sxx - sx * sx;
    return den != 0 ? (n * sxy - sx * sy) / den : 0.0;
}

}  // namespace

UcsTest::UcsTest(UcsSetup setup) : m_setup(setup) {
    if (!(setup.height > 0 && setup.diameter > 0 && setup.particles >= 50 && setup.strainPerCrossing > 0))
        throw ParameterError("ucs_test", "need positive size, >= 50 particles and a loading rate");
}

UcsResult UcsTest::run() const {
    const UcsSetup& u = m_setup;
    const double radius = 0.5 * u.diameter;
    // Mean sphere radius if the cylinder packs to a solid fraction of about 0.55.
    const double rMean = std::cbrt(0.55 * kPi * radius * radius * u.height / u.particles * 3.0 / (4.0 * kPi));
    // Centres within radius - rMean of the axis, so the spheres fill the mantle to ~radius.
    const double rCentre = radius - rMean;
    SourceGrid g;
    g.cellSize = u.diameter / 80.0;
    g.cols = g.rows = 84;
    g.originX = -0.5 * g.cols * g.cellSize;
    g.originY = 0.5 * g.rows * g.cellSize;
    for (int r = 0; r < g.rows; ++r)
        for (int c = 0; c < g.cols; ++c) {
            const double x = g.originX + (c + 0.5) * g.cellSize, y = g.originY - (r + 0.5) * g.cellSize;
            const bool in = std::hypot(x, y) <= rCentre;
            g.bottom.push_back(0.0);
            g.thickness.push_back(in ? u.height : 0.0);
            g.part.push_back(in ? 1 : 0);
        }
    PackingOptions po;
    po.count = u.particles;
    po.radiusRatio = u.radiusRatio;
    po.seed = u.seed;
    po.monitors = {};  // none
    po.threads = u.threads;
    const SourcePacking pack = SourcePacker(po).pack(g);

    SimulationSettings s;
    s.gravity = Vec3::Zero();
    s.localDamping = u.localDamping;
    // Local damping acts per step, so the quasi-static curve depends on the step; Table 2's
    // calibration of record was made with the global (smaller) estimate: keep it.
    s.perParticleTimestep = false;
    s.threads = u.threads;
    Simulation sim(s);
    const std::size_t n = pack.position.size();
    double zMin = 1e300, zMax = -1e300, rAvg = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        zMin = std::min(zMin, pack.position[i].z() - pack.radius[i]);
        zMax = std::max(zMax, pack.position[i].z() + pack.radius[i]);
        rAvg += pack.radius[i] / static_cast<double>(n);
    }
    // Platens: the spheres within one mean diameter of each end, made practically rigid.
    std::vector<std::int32_t> top, bottom, mantle;
    std::vector<double> mantleR0;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec3& p = pack.position[i];
        double density = u.density;
        if (p.z() < zMin + 2 * rAvg) {
            bottom.push_back(static_cast<std::int32_t>(i));
            density *= 1e9;
        } else if (p.z() > zMax - 2 * rAvg) {
            top.push_back(static_cast<std::int32_t>(i));
            density *= 1e9;
        } else if (std::hypot(p.x(), p.y()) > rCentre - 1.5 * rAvg && p.z() > zMin + 0.25 * u.height &&
                   p.z() < zMin + 0.75 * u.height) {
            mantle.push_back(static_cast<std::int32_t>(i));
            mantleR0.push_back(std::hypot(p.x(), p.y()));
        }
        sim.addParticle(p, pack.radius[i], density);
    }
    if (top.empty() || bottom.empty() || mantle.empty())
        throw ParameterError("ucs_test", "sample too small to form platens and a mantle");
    sim.setContactLaw(0, 0, ContactLaw::linear(u.contactNormalStiffness, u.contactShearStiffness, u.friction));
    auto module = std::make_unique<ParallelBondModule>(u.bond);
    // Every neighbour pair is bonded (one part), including the platen spheres (glued platens).
    for (const auto& [a, b] : pack.bonds) module->addBond(sim, a, b);
    ParallelBondModule* bonds = module.get();
    sim.addModule(std::move(module));

    // Loading speed from a bar-wave estimate of the modulus (P&C eq. 5 read backwards):
    // E ~ kn / (4 R) + kn_bar * 2 R. Each platen moves at half the speed.
    const double eEst = u.contactNormalStiffness / (4 * rAvg) + u.bond.normalStiffness * 2 * rAvg;
    const double wave = std::sqrt(eEst / u.density);
    const double speed = u.strainPerCrossing * wave;
    const double area = kPi * radius * radius;
    const double h0 = u.height;

    UcsResult res;
    res.bonds = bonds->bonds().size();
    res.porosity = 1.0 - pack.solidVolume / (area * u.height);
    double peak = 0.0;
    const std::int64_t chunk = 20;
    auto meanZ = [&](const std::vector<std::int32_t>& ids) {
        double z = 0;
        for (auto i : ids) z += sim.positions()[i].z();
        return z / static_cast<double>(ids.size());
    };
    const double gap0 = meanZ(top) - meanZ(bottom);
    // The platen speed ramps up over the first chunks (a sudden start sends a stress wave that
    // a small sample reads as an early peak), and the stop test waits for the ramp to end.
    const int ramp = 25;
    for (int guard = 0; guard < 200000; ++guard) {
        const double speedNow = speed * std::min(1.0, (guard + 1.0) / ramp);
        auto v = sim.velocities();
        auto w = sim.angularVelocities();
        for (auto i : top) {
            v[i] = Vec3(0, 0, -0.5 * speedNow);
            w[i].setZero();
        }
        for (auto i : bottom) {
            v[i] = Vec3(0, 0, 0.5 * speedNow);
            w[i].setZero();
        }
        sim.run(chunk);
        double fTop = 0, fBottom = 0;
        for (auto i : top) fTop += sim.forces()[i].z();
        for (auto i : bottom) fBottom += sim.forces()[i].z();
        const double stress = 0.5 * (fTop - fBottom) / area;
        const double strain = (gap0 - (meanZ(top) - meanZ(bottom))) / h0;
        double lat = 0;
        for (std::size_t k = 0; k < mantle.size(); ++k) {
            const Vec3& p = sim.positions()[mantle[k]];
            lat += (std::hypot(p.x(), p.y()) - mantleR0[k]) / mantleR0[k];
        }
        lat /= static_cast<double>(mantle.size());
        res.strain.push_back(strain);
        res.stress.push_back(stress);
        res.lateralStrain.push_back(lat);
        if (stress > peak) {
            peak = stress;
            res.strainAtPeak = strain;
        }
        if ((guard > 2 * ramp && peak > 0 && stress < (1 - u.postPeakDrop) * peak && strain > res.strainAtPeak) ||
            strain > u.maxStrain)
            break;
    }
    res.steps = sim.step();
    res.ucs = peak;
    res.bondsBroken = bonds->bonds().brokenCount();
    std::vector<double> ex, sy, ly;
    for (std::size_t k = 0; k < res.strain.size() && res.strain[k] <= res.strainAtPeak; ++k)
        if (res.stress[k] >= 0.2 * peak && res.stress[k] <= 0.5 * peak) {
            ex.push_back(res.strain[k]);
            sy.push_back(res.stress[k]);
            ly.push_back(res.lateralStrain[k]);
        }
    if (ex.size() < 3)
        throw SimulationError(sim.step(), sim.time(), -1,
                              "UCS test: fewer than 3 samples between 20 % and 50 % of the peak (" +
                                  std::to_string(ex.size()) + "); load more slowly (smaller strain per crossing)");
    res.youngsModulus = slope(ex, sy);
    // Axial strain is positive in shortening, lateral strain positive in expansion.
    res.poissonRatio = slope(ex, ly);
    return res;
}

}  // namespace rockslide::dem
