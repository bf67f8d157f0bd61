#include "dem/bonds/ParallelBondModule.hpp"

#include "dem/Simulation.hpp"

namespace rockslide::dem {

ParallelBondModule::ParallelBondModule(ParallelBondParams params) : m_bonds(params) {}

void ParallelBondModule::addBond(const Simulation& sim, std::int32_t a, std::int32_t b) {
    m_bonds.add(a, b, sim.positions().data(), sim.radii().data(), sim.size());
}

void ParallelBondModule::addForces(Simulation& sim) {
    BondParticleView view;
    view.count = sim.size();
    view.position = sim.positions().data();
    view.velocity = sim.velocities().data();
    view.angularVelocity = sim.angularVelocities().data();
    view.radius = sim.radii().data();
    view.force = sim.forces().data();
    view.torque = sim.torques().data();
    // The forces of step n+1 are evaluated at time (n+1) dt: breaks are stamped with it.
    const double dt = sim.timestep();
    m_bonds.step(view, sim.time() + dt, dt, sim.threads());
}

void ParallelBondModule::addParticleStiffness(const Simulation& sim, std::span<double> k) const {
    m_bonds.addParticleStiffness(sim.radii().data(), k);
}

ModuleEnergy ParallelBondModule::energy() const {
    ModuleEnergy e;
    e.elastic = m_bonds.elasticEnergy();
    e.dissipated = m_bonds.releasedEnergy();
    return e;
}

void ParallelBondModule::save(std::ostream& out) const { m_bonds.save(out); }
void ParallelBondModule::load(std::istream& in) { m_bonds.load(in); }

}  // namespace rockslide::dem
