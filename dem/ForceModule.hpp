#pragma once
// A force module adds forces and torques to particles once per step, outside the pair-contact
// loop: parallel bonds, and later the unmodelled effects the diagnosis adds (entrainment,
// velocity-weakening basal friction, ...). One virtual call per module per step, never per
// contact. Modules own their per-item state and save it in checkpoints.
#include <cstdint>
#include <iosfwd>
#include <span>
#include <string>

namespace rockslide::dem {

class Simulation;

struct ModuleEnergy {
    double elastic = 0.0;    // J stored now
    double dissipated = 0.0; // J dissipated so far
};

class ForceModule {
public:
    virtual ~ForceModule() = default;
    virtual std::string name() const = 0;
    // Called once per step after contact forces, before integration. Adds into the
    // simulation's force/torque arrays. Must be deterministic for a given thread count.
    virtual void addForces(Simulation& sim) = 0;
    // Adds to k[i] the stiffness (N/m; a rotational one as its translational equivalent) this
    // module couples particle i with, for the critical timestep min_i sqrt(m_i / k_i) (PFC's
    // per-particle estimate). It must not depend on the history of the run, so that the
    // timestep of a run is fixed by its set-up.
    virtual void addParticleStiffness(const Simulation& sim, std::span<double> k) const {}
    virtual ModuleEnergy energy() const { return {}; }
    virtual void save(std::ostream& out) const = 0;
    virtual void load(std::istream& in) = 0;
};

}  // namespace rockslide::dem
