#pragma once
// A force module adds forces and torques to particles once per step, outside the pair-contact
// loop: parallel bonds, and later the unmodelled effects the diagnosis adds (entrainment,
// velocity-weakening basal friction, ...). One virtual call per module per step, never per
// contact. Modules own their per-item state and save it in checkpoints.
#include <cstdint>
#include <iosfwd>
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
    // Largest stiffness (N/m) this module couples a particle with, for the critical timestep.
    virtual double maxStiffness(const Simulation& sim) const { return 0.0; }
    virtual ModuleEnergy energy() const { return {}; }
    virtual void save(std::ostream& out) const = 0;
    virtual void load(std::istream& in) = 0;
};

}  // namespace rockslide::dem
