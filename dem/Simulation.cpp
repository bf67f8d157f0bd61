// Simulation: particles, laws, walls, time stepping, guard rails, diagnostics.
// Forces are in SimulationForces.cpp, neighbour lists in SimulationNeighbours.cpp,
// checkpoints in SimulationCheckpoint.cpp.
#include "dem/Simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <numbers>

#include "dem/contact/SubModels.hpp"
#include "dem/detail/SimulationImpl.hpp"
#include "dem/Errors.hpp"

namespace rockslide::dem {
namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

Simulation::Simulation(SimulationSettings settings)
    : m_settings(std::move(settings)), m_impl(std::make_unique<Impl>()) {}

Simulation::~Simulation() = default;

std::int32_t Simulation::addParticle(const Vec3& position, double radius, double density,
                                     std::int32_t material, std::int32_t group) {
    if (!(std::isfinite(radius) && radius > 0.0))
        throw ParameterError("particles.radius",
                          fmt::format("particle {}: radius {} m is not positive", size(), radius),
                          "give every particle a positive radius");
    if (!(std::isfinite(density) && density > 0.0))
        throw ParameterError("particles.density",
                          fmt::format("particle {}: density {} kg/m3 is not positive", size(), density),
                          "give every particle a positive density");
    if (!position.allFinite())
        throw ParameterError("particles.position",
                          fmt::format("particle {}: position is not finite", size()), "");
    if (material < 0)
        throw ParameterError("particles.material", "material ids must be >= 0", "");
    const double mass = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius * density;
    const double inertia = 0.4 * mass * radius * radius;
    m_x.push_back(position);
    m_v.push_back(Vec3::Zero());
    m_w.push_back(Vec3::Zero());
    m_f.push_back(Vec3::Zero());
    m_t.push_back(Vec3::Zero());
    m_r.push_back(radius);
    m_m.push_back(mass);
    m_invM.push_back(1.0 / mass);
    m_inertia.push_back(inertia);
    m_invI.push_back(1.0 / inertia);
    m_material.push_back(material);
    m_group.push_back(group);
    m_flags.push_back(0);
    m_impl->prepared = false;
    m_impl->listsValid = false;
    m_impl->forcesValid = false;
    return static_cast<std::int32_t>(m_x.size() - 1);
}

void Simulation::reserve(std::size_t n) {
    for (auto* a : {&m_x, &m_v, &m_w, &m_f, &m_t}) a->reserve(n);
    for (auto* a : {&m_r, &m_m, &m_invM, &m_inertia, &m_invI}) a->reserve(n);
    m_material.reserve(n);
    m_group.reserve(n);
    m_flags.reserve(n);
}

void Simulation::setFixed(std::int32_t i, bool fixed) {
    if (fixed) {
        m_flags[i] |= FlagFixed;
        m_v[i].setZero();
        m_w[i].setZero();
    } else {
        m_flags[i] &= static_cast<std::uint8_t>(~FlagFixed);
    }
}

void Simulation::setMass(std::int32_t i, double mass) {
    if (!(std::isfinite(mass) && mass > 0.0))
        throw SimulationError(m_step, m_time, i, fmt::format("mass {} kg is not positive", mass));
    m_m[i] = mass;
    m_invM[i] = 1.0 / mass;
    m_inertia[i] = 0.4 * mass * m_r[i] * m_r[i];
    m_invI[i] = 1.0 / m_inertia[i];
    m_impl->listsValid = false;  // the pairs' effective masses (PairConst)
}

void Simulation::setRotationLocked(std::int32_t i, bool locked) {
    if (locked) {
        m_flags[i] |= FlagRotationLocked;
        m_w[i].setZero();
    } else {
        m_flags[i] &= static_cast<std::uint8_t>(~FlagRotationLocked);
    }
}

void Simulation::setGroupFixed(std::int32_t group, bool fixed) {
    for (std::size_t i = 0; i < size(); ++i)
        if (m_group[i] == group && !(m_flags[i] & FlagLost)) setFixed(static_cast<std::int32_t>(i), fixed);
}

std::size_t Simulation::lostCount() const {
    return static_cast<std::size_t>(
        std::count_if(m_flags.begin(), m_flags.end(), [](std::uint8_t f) { return f & FlagLost; }));
}

void Simulation::setContactLaw(std::int32_t a, std::int32_t b, const ContactLaw& law) {
    if (a < 0 || b < 0) throw ParameterError("contact_law", "material ids must be >= 0", "");
    law.validate();
    Impl& s = *m_impl;
    const std::int32_t need = std::max(a, b) + 1;
    if (need > s.nMaterials) {
        std::vector<ContactLaw> laws(static_cast<std::size_t>(need * need));
        std::vector<std::uint8_t> set(static_cast<std::size_t>(need * need), 0);
        for (std::int32_t p = 0; p < s.nMaterials; ++p)
            for (std::int32_t q = 0; q < s.nMaterials; ++q) {
                laws[p * need + q] = s.laws[p * s.nMaterials + q];
                set[p * need + q] = s.lawSet[p * s.nMaterials + q];
            }
        s.laws = std::move(laws);
        s.lawSet = std::move(set);
        s.nMaterials = need;
    }
    s.laws[a * s.nMaterials + b] = law;
    s.laws[b * s.nMaterials + a] = law;
    s.lawSet[a * s.nMaterials + b] = 1;
    s.lawSet[b * s.nMaterials + a] = 1;
    s.prepared = false;
    s.listsValid = false;
}

const ContactLaw* Simulation::contactLaw(std::int32_t a, std::int32_t b) const {
    const Impl& s = *m_impl;
    if (a < 0 || b < 0 || a >= s.nMaterials || b >= s.nMaterials) return nullptr;
    return s.lawSet[a * s.nMaterials + b] ? &s.laws[a * s.nMaterials + b] : nullptr;
}

void Simulation::setWallMesh(WallMesh mesh) {
    const auto nv = static_cast<std::int32_t>(mesh.vertices.size());
    if (mesh.surfaceIds.size() != mesh.triangles.size())
        throw ParameterError("walls.mesh.surface_ids",
                          fmt::format("{} surface ids for {} triangles", mesh.surfaceIds.size(),
                                      mesh.triangles.size()),
                          "give one surface id per triangle");
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
        for (auto v : mesh.triangles[t])
            if (v < 0 || v >= nv)
                throw ParameterError("walls.mesh.triangles",
                                  fmt::format("triangle {} indexes vertex {} of {}", t, v, nv), "");
        if (mesh.surfaceIds[t] < 0)
            throw ParameterError("walls.mesh.surface_ids",
                              fmt::format("triangle {} has negative surface id", t), "");
    }
    for (const auto& v : mesh.vertices)
        if (!v.allFinite()) throw ParameterError("walls.mesh.vertices", "non-finite vertex", "");
    m_mesh = std::move(mesh);
    detail::buildTopology(m_mesh, m_impl->topo);
    m_impl->prepared = false;
    m_impl->listsValid = false;
}

void Simulation::setSurfaceMaterial(std::int32_t surfaceId, std::int32_t material) {
    if (surfaceId < 0 || material < 0)
        throw ParameterError("walls.surface_material", "ids must be >= 0", "");
    auto& sm = m_impl->surfaceMaterial;
    if (static_cast<std::size_t>(surfaceId) >= sm.size()) sm.resize(surfaceId + 1, -1);
    sm[surfaceId] = material;
    m_impl->prepared = false;
}

void Simulation::setWallFriction(std::vector<double> muPerTriangle) {
    m_impl->wallFriction = std::move(muPerTriangle);
    m_impl->prepared = false;
}

const std::vector<double>& Simulation::wallFriction() const { return m_impl->wallFriction; }

std::int32_t Simulation::addPlane(const Vec3& point, const Vec3& normal, std::int32_t material) {
    if (!(normal.norm() > 0.0) || !point.allFinite() || !normal.allFinite())
        throw ParameterError("walls.plane", "a plane needs a finite point and non-zero normal", "");
    m_impl->planes.push_back({point, normal.normalized(), material});
    m_impl->prepared = false;
    m_impl->listsValid = false;  // the plane candidates
    return static_cast<std::int32_t>(m_impl->planes.size() - 1);
}

void Simulation::setPlane(std::int32_t index, const Vec3& point, const Vec3& normal) {
    auto& planes = m_impl->planes;
    if (index < 0 || static_cast<std::size_t>(index) >= planes.size())
        throw ParameterError("walls.plane", fmt::format("no plane {}", index), "");
    if (!(normal.norm() > 0.0) || !point.allFinite() || !normal.allFinite())
        throw ParameterError("walls.plane", "a plane needs a finite point and non-zero normal", "");
    planes[index].point = point;
    planes[index].normal = normal.normalized();
    m_impl->listsValid = false;  // the plane candidates
}

std::size_t Simulation::planeCount() const { return m_impl->planes.size(); }

ForceModule& Simulation::addModule(std::unique_ptr<ForceModule> module) {
    m_modules.push_back(std::move(module));
    m_impl->prepared = false;
    return *m_modules.back();
}

bool Simulation::modulesActive() const {
    return std::any_of(m_modules.begin(), m_modules.end(), [](const auto& mod) { return mod->active(); });
}

int Simulation::threads() const {
    // A system of fewer than kMinParallelParticles runs on one thread: a parallel region and
    // its barriers cost more than they save there, and on a loaded machine a barrier can wait a
    // whole time slice. Results do not depend on the thread count.
    if (size() < kMinParallelParticles) return 1;
    return m_settings.threads > 0 ? m_settings.threads : omp_get_max_threads();
}

// ---------------------------------------------------------------------------------------------
// Timestep

double Simulation::criticalTimestep() const { return criticalTimestep(nullptr); }

double Simulation::criticalTimestepNow() const {
    std::vector<std::int32_t> contacts = contactCounts();
    for (std::size_t i = 0; i < contacts.size(); ++i) contacts[i] += wallContacts(static_cast<std::int32_t>(i));
    return criticalTimestep(&contacts);
}

// contacts: touching contacts per particle (criticalTimestepNow()); null: one spring each.
double Simulation::criticalTimestep(const std::vector<std::int32_t>* contacts) const {
    const Impl& s = *m_impl;
    if (size() == 0) return std::numeric_limits<double>::infinity();
    double mMin = std::numeric_limits<double>::infinity();
    double rSqrtRhoMin = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < size(); ++i) {
        mMin = std::min(mMin, m_m[i]);
        const double rho = m_m[i] / (4.0 / 3.0 * std::numbers::pi * m_r[i] * m_r[i] * m_r[i]);
        rSqrtRhoMin = std::min(rSqrtRhoMin, m_r[i] * std::sqrt(rho));
    }
    double kMax = 0.0;
    double dt = std::numeric_limits<double>::infinity();
    for (std::int32_t a = 0; a < s.nMaterials; ++a)
        for (std::int32_t b = a; b < s.nMaterials; ++b) {
            if (!s.lawSet[a * s.nMaterials + b]) continue;
            // Each normal model's bound: the stiffest linear spring (k_max, below) or the
            // Rayleigh time of Hertz (dem/contact/Normal*.hpp).
            const ContactLaw& law = s.laws[a * s.nMaterials + b];
            contact::withModel(contact::NormalModels{}, static_cast<std::uint8_t>(law.normal),
                               [&]<class N>() { N::timestepBound(law, rSqrtRhoMin, kMax, dt); });
        }
    // Per particle (as PFC): sqrt(m_i / (k_max + module stiffness of i)); with no module it is
    // sqrt(m_min / k_max).
    if (m_modules.empty() && !contacts) {
        if (kMax > 0.0) dt = std::min(dt, std::sqrt(mMin / kMax));
        return dt;
    }
    std::vector<double> k(size(), kMax);
    if (contacts)
        for (std::size_t i = 0; i < size(); ++i) k[i] = kMax * std::max<std::int32_t>(1, (*contacts)[i]);
    for (const auto& mod : m_modules) mod->addParticleStiffness(*this, k);
    if (!m_settings.perParticleTimestep) {
        const double kAll = *std::max_element(k.begin(), k.end());
        if (kAll > 0.0) dt = std::min(dt, std::sqrt(mMin / kAll));
        return dt;
    }
    for (std::size_t i = 0; i < size(); ++i)
        if (k[i] > 0.0) dt = std::min(dt, std::sqrt(m_m[i] / k[i]));
    return dt;
}

double Simulation::timestep() const {
    if (m_impl->prepared) return m_impl->dt;  // the one in use (a resumed run keeps its own)
    if (m_settings.timestep > 0.0) return m_settings.timestep;
    return m_settings.timestepSafety * criticalTimestep();
}

// ---------------------------------------------------------------------------------------------
// Preparation: compile laws, check that every pair that can meet has a law, walls, timestep.

void Simulation::prepare() {
    Impl& s = *m_impl;
    if (s.prepared) return;
    if (!(m_settings.timestepSafety > 0.0 && m_settings.timestepSafety <= 1.0))
        throw ParameterError("timestep_safety", "must be in (0, 1]", "");
    std::vector<std::uint8_t> used(static_cast<std::size_t>(s.nMaterials), 0);
    std::int32_t maxMat = -1;
    for (auto m : m_material) maxMat = std::max(maxMat, m);
    if (maxMat >= s.nMaterials)
        throw SimulationError(m_step, m_time, -1,
                              fmt::format("particle material {} has no contact law "
                                          "(call setContactLaw({}, {}, ...))",
                                          maxMat, maxMat, maxMat));
    for (auto m : m_material) used[m] = 1;
    for (std::int32_t a = 0; a < s.nMaterials; ++a)
        for (std::int32_t b = 0; b < s.nMaterials; ++b)
            if (used[a] && used[b] && !s.lawSet[a * s.nMaterials + b])
                throw SimulationError(m_step, m_time, -1,
                                      fmt::format("no contact law between particle materials {} and {}", a, b));
    // Walls
    s.topo.triMaterial.assign(m_mesh.triangles.size(), -1);
    for (std::size_t t = 0; t < m_mesh.triangles.size(); ++t) {
        const auto sid = m_mesh.surfaceIds[t];
        const std::int32_t mat = static_cast<std::size_t>(sid) < s.surfaceMaterial.size()
                                     ? s.surfaceMaterial[sid] : -1;
        if (mat < 0)
            throw SimulationError(m_step, m_time, -1,
                                  fmt::format("wall surface id {} has no material (call "
                                              "setSurfaceMaterial({}, material))", sid, sid));
        s.topo.triMaterial[t] = mat;
    }
    if (!s.wallFriction.empty()) {
        if (s.wallFriction.size() != m_mesh.triangles.size())
            throw ParameterError("walls.friction",
                              fmt::format("{} friction values for {} wall triangles", s.wallFriction.size(),
                                          m_mesh.triangles.size()),
                              "give one friction per triangle of the wall mesh (or none)");
        for (std::size_t t = 0; t < s.wallFriction.size(); ++t)
            if (!(std::isfinite(s.wallFriction[t]) && s.wallFriction[t] >= 0.0))
                throw ParameterError("walls.friction", fmt::format("triangle {} has the friction {}", t, s.wallFriction[t]),
                                  "give a friction coefficient >= 0 for every triangle");
    }
    auto checkWall = [&](std::int32_t wallMat, const std::string& what) {
        for (std::int32_t a = 0; a < s.nMaterials; ++a)
            if (used[a] && (wallMat >= s.nMaterials || !s.lawSet[a * s.nMaterials + wallMat]))
                throw SimulationError(m_step, m_time, -1,
                                      fmt::format("no contact law between particle material {} and "
                                                  "wall material {} ({})", a, wallMat, what));
    };
    {
        std::vector<std::int32_t> wallMats(s.topo.triMaterial);
        std::sort(wallMats.begin(), wallMats.end());
        wallMats.erase(std::unique(wallMats.begin(), wallMats.end()), wallMats.end());
        for (auto wm : wallMats) checkWall(wm, "mesh");
        for (const auto& p : s.planes) checkWall(p.material, "plane");
    }
    s.compiled.assign(s.laws.size(), CompiledLaw{});
    for (std::size_t k = 0; k < s.laws.size(); ++k)
        if (s.lawSet[k]) s.compiled[k] = detail::compileLaw(s.laws[k]);
    double rMax = 0.0;
    for (double r : m_r) rMax = std::max(rMax, r);
    s.skin = m_settings.skin > 0.0 ? m_settings.skin : 0.25 * rMax;
    detail::buildTriangleGrid(m_mesh, s.topo, 2.0 * (rMax + s.skin));
    s.wallAt.clear();  // every wall list queried again (the mesh, the particles or the skin changed)
    s.dt = timestep();
    const double dtc = criticalTimestep();
    if (!(s.dt > 0.0) || !std::isfinite(s.dt))
        throw SimulationError(m_step, m_time, -1,
                              "no usable timestep (no stiffness known: set contact laws or "
                              "settings().timestep)");
    if (s.dt > dtc * (1.0 + 1e-12))
        throw SimulationError(m_step, m_time, -1,
                              fmt::format("timestep {:.6g} s is above the critical timestep "
                                          "{:.6g} s (lower settings().timestep)", s.dt, dtc));
    s.prepared = true;
}

// ---------------------------------------------------------------------------------------------
// Time stepping: velocity Verlet (kick-drift-kick).
//   v(n+1/2) = v(n) + dt/2 F(n)/m;  x(n+1) = x(n) + dt v(n+1/2);
//   F(n+1) = F(x(n+1), v(n+1/2));   v(n+1) = v(n+1/2) + dt/2 F(n+1)/m.
// Symplectic and second order for conservative forces (Verlet 1967; Allen & Tildesley 1987),
// with velocities at whole steps for energy bookkeeping; positions are identical to PFC's
// centred-difference (leapfrog) scheme.

std::int64_t Simulation::run(std::int64_t steps, const StepCallback& callback, std::int64_t every) {
    if (m_settings.reorderInterval < 0)
        throw ParameterError("reorder_interval", fmt::format("{} steps is negative", m_settings.reorderInterval),
                          "give 0 (never) or a number of steps");
    const auto reorderStep = [&](std::int64_t step) {
        return m_settings.reorderInterval > 0 && step % m_settings.reorderInterval == 0;
    };
    prepare();
    Impl& s = *m_impl;
    const int nt = threads();
    s.gather(*this, nt);
    // The thread partition: every list build redraws it for nt; lists kept from an earlier
    // run() or a checkpoint may carry one for another thread count.
    if (s.splitThreads != nt) s.planPartition(*this, nt);
    if (!s.forcesValid) {
        // Forces at the start state: no time has passed, so no shear increment, no dissipation.
        s.reorderDue = reorderStep(m_step);
        s.fuseKick = false;
        s.ensureLists(*this, nt);
        s.computeForces(*this, nt, 0.0);
        s.forcesValid = true;
    }
    double dt = s.dt;
    double half = 0.5 * dt;
    const std::int64_t dtInterval = m_settings.timestep > 0.0 ? 0 : m_settings.timestepUpdateInterval;
    const auto n = static_cast<std::int64_t>(size());
    Impl::Placed& P = s.placed;
    std::int64_t done = 0;
    // The second kick of a step is deferred into the next step's first loop (one pass over the
    // particles instead of two) unless full-step velocities are needed (guards, callback, end
    // of run). The arithmetic is the same either way: v += h a; v += h a; x += dt v.
    bool pendingKick = false;
    bool kicked = false;  // this step's kick and drift done by the last force pass
    for (; done < steps; ++done) {
        // (Deferred second kick,) first kick and drift, with the largest displacement since the
        // last list build.
        double maxDisp2 = 0.0;
        double lx = kInf, ly = kInf, lz = kInf, hx = -kInf, hy = -kInf, hz = -kInf;  // bounds of the displacements
        if (kicked) {  // done by the last force pass
            maxDisp2 = s.driftMax2;
            lx = s.driftLo[0], ly = s.driftLo[1], lz = s.driftLo[2];
            hx = s.driftHi[0], hy = s.driftHi[1], hz = s.driftHi[2];
        } else {
            const bool pend = pendingKick;
            s.shareEvenly(s.particleShare, n);
#pragma omp parallel num_threads(nt) reduction(max : maxDisp2, hx, hy, hz) reduction(min : lx, ly, lz)
            s.forParticles(s.particleShare, n, [&](std::int64_t p) {
                detail::widenDrift(s.kickDrift(p, pend, dt, P.f[p], P.t[p]), maxDisp2, lx, ly, lz, hx, hy, hz);
            });
        }
        pendingKick = false;
        // When the lists must be rebuilt (min/max are exact, so the decision does not depend on
        // the thread count). Wall candidates hold every triangle within r + skin of a particle:
        // valid while no particle has moved more than the skin. A pair list holds every pair
        // within r_i + r_j + skin: valid while |dx_i - dx_j| <= skin for all pairs, and
        // |dx_i - dx_j| <= |dx_i - u| + |dx_j - u| for any u; with u = 0 (the usual test,
        // max |dx| <= skin/2) or u = the centre of the box bounding all displacements (max
        // |dx - u| <= its half-diagonal), whichever bound is smaller. A flowing mass moves
        // together, so the second is often about half the first: about half the rebuilds.
        if (n > 0) {
            const double halfDiag2 = 0.25 * ((hx - lx) * (hx - lx) + (hy - ly) * (hy - ly) + (hz - lz) * (hz - lz));
            const double pairBound2 = std::min(maxDisp2, halfDiag2);
            if (maxDisp2 > s.skin * s.skin || pairBound2 > 0.25 * s.skin * s.skin) s.listsValid = false;
        }
        if (reorderStep(m_step + 1)) {  // a new spatial order, with new lists
            s.reorderDue = true;
            s.listsValid = false;
        }
        const std::int64_t stepNow = m_step + 1;
        const bool guardDue = m_settings.guardInterval > 0 && stepNow % m_settings.guardInterval == 0;
        const bool callbackDue = callback && every > 0 && stepNow % every == 0;
        const bool dtDue = dtInterval > 0 && stepNow % dtInterval == 0;  // a new timestep after this step
        const bool updateDue = moduleUpdateDue(stepNow);  // a module's update() (ForceModule.hpp)
        const bool fullStep = guardDue || callbackDue || dtDue || updateDue || done + 1 == steps;  // full-step velocities needed
        // Unless so, or modules or local damping come after the contact forces, the force pass
        // ends with the next step's kick and drift, each particle once its force is complete.
        s.fuseKick = !fullStep && !modulesActive() && !(m_settings.localDamping > 0.0);
        s.ensureLists(*this, nt);
        s.computeForces(*this, nt, dt);
        kicked = s.fuseKick;
        ++m_step;
        m_time += dt;
        if (fullStep) {
            // Second kick now: full-step velocities.
            s.shareEvenly(s.particleShare, n);
#pragma omp parallel num_threads(nt)
            s.forParticles(s.particleShare, n, [&](std::int64_t p) {
                const std::uint8_t fl = P.flags[p];
                if (fl & FlagFixed) return;
                Impl::Motion& m = s.motion[p];
                const Vec3 v = s.velocity(p) + half * P.invM[p] * P.f[p];
                m.vx = v.x(), m.vy = v.y(), m.vz = v.z();
                if (!(fl & FlagRotationLocked)) {
                    const Vec3 w = s.angularVelocity(p) + half * P.invI[p] * P.t[p];
                    m.wx = w.x(), m.wy = w.y(), m.wz = w.z();
                }
            });
        } else {
            pendingKick = !kicked;
        }
        if (guardDue || callbackDue || updateDue || dtDue) s.scatter(*this, nt);  // the public arrays, for these
        if (guardDue && checkGuards()) s.gather(*this, nt);  // it froze lost particles
        if (updateDue && updateModules(stepNow)) s.gather(*this, nt);  // what the modules changed
        if (dtDue) {
            // The critical timestep of the state now, its contacts counted (bonds broken since
            // set it higher). At a whole step, after the modules' updates of this step (which
            // used its length), so each half kick uses its own step's length: velocity Verlet
            // with a variable step, v(n+1/2) = v(n) + dt_n/2 a(n), x(n+1) = x(n) + dt_n v(n+1/2),
            // v(n+1) = v(n+1/2) + dt_n/2 a(n+1). It depends on the step number and the state
            // only, so a resumed run (its checkpoint holds the timestep in use) and any thread
            // count step the same.
            s.dt = m_settings.timestepSafety * criticalTimestepNow();
            dt = s.dt;
            half = 0.5 * dt;
        }
        if (callbackDue) {
            const bool goOn = callback(*this);
            s.gather(*this, nt);  // what the callback changed
            if (!goOn) {
                ++done;
                break;
            }
            if (!s.prepared) return done + 1 + run(steps - done - 1, callback, every);
        }
    }
    s.scatter(*this, nt);
    if (checkGuards()) s.gather(*this, nt);
    return done;
}

std::int64_t Simulation::runUntil(double endTime, const StepCallback& callback, std::int64_t every) {
    prepare();
    const std::int64_t dtInterval = m_settings.timestep > 0.0 ? 0 : m_settings.timestepUpdateInterval;
    std::int64_t done = 0;
    // In pieces that end where the timestep may change, each as many steps of its timestep as
    // reach endTime.
    for (;;) {
        const double remaining = endTime - m_time;
        if (remaining <= 0.0) return done;
        const auto toEnd = static_cast<std::int64_t>(std::ceil(remaining / m_impl->dt - 1e-9));
        const std::int64_t steps = dtInterval > 0 ? std::min(toEnd, dtInterval - m_step % dtInterval) : toEnd;
        if (steps <= 0) return done;
        const std::int64_t ran = run(steps, callback, every);
        done += ran;
        if (ran < steps || steps == toEnd) return done;  // the callback stopped it, or the end
    }
}

bool Simulation::moduleUpdateDue(std::int64_t step) const {
    for (const auto& mod : m_modules) {
        const std::int64_t k = mod->updateInterval();
        if (k > 0 && step % k == 0) return true;
    }
    return false;
}

bool Simulation::updateModules(std::int64_t step) {
    bool changed = false;
    for (auto& mod : m_modules) {
        const std::int64_t k = mod->updateInterval();
        if (k > 0 && step % k == 0) changed |= mod->update(*this);
    }
    return changed;
}

bool Simulation::checkGuards() {
    const auto n = static_cast<std::int64_t>(size());
    bool froze = false;
    const double vmax2 = m_settings.maxSpeed * m_settings.maxSpeed;
    for (std::int64_t i = 0; i < n; ++i) {
        if (m_flags[i] & FlagLost) continue;
        if (!m_x[i].allFinite() || !m_v[i].allFinite() || !m_w[i].allFinite())
            throw SimulationError(m_step, m_time, i,
                                  "position or velocity is NaN/inf (timestep too large, or a "
                                  "stiffness or damping out of range)");
        if (m_v[i].squaredNorm() > vmax2)
            throw SimulationError(m_step, m_time, i,
                                  fmt::format("runaway speed {:.6g} m/s above the limit {:.6g} m/s",
                                              m_v[i].norm(), m_settings.maxSpeed));
        const bool outside = (m_x[i].array() < m_settings.domainMin.array()).any() ||
                             (m_x[i].array() > m_settings.domainMax.array()).any();
        if (outside) {
            if (m_settings.lostPolicy == LostPolicy::Error)
                throw SimulationError(m_step, m_time, i,
                                      fmt::format("particle lost: at ({:.6g}, {:.6g}, {:.6g}) m, "
                                                  "outside the domain box", m_x[i].x(), m_x[i].y(),
                                                  m_x[i].z()));
            m_flags[i] |= FlagLost | FlagFixed;
            m_v[i].setZero();
            m_w[i].setZero();
            froze = true;
        }
    }
    return froze;
}

// ---------------------------------------------------------------------------------------------
// The engine's order (SimulationImpl.hpp): public arrays <-> placed.

void Simulation::Impl::gather(const Simulation& sim, int nt) {
    const auto n = static_cast<std::int64_t>(sim.size());
    for (auto i = static_cast<std::int64_t>(order.size()); i < n; ++i) order.push_back(static_cast<std::int32_t>(i));
    placeOf.resize(static_cast<std::size_t>(n));
    for (std::int64_t p = 0; p < n; ++p) placeOf[order[p]] = static_cast<std::int32_t>(p);
    Placed& P = placed;
    for (auto* a : {&P.f, &P.t}) a->resize(static_cast<std::size_t>(n));
    posr.resize(static_cast<std::size_t>(n));
    motion.resize(static_cast<std::size_t>(n));
    for (auto* a : {&P.m, &P.invM, &P.invI}) a->resize(static_cast<std::size_t>(n));
    P.material.resize(static_cast<std::size_t>(n));
    P.flags.resize(static_cast<std::size_t>(n));
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::int64_t p = 0; p < n; ++p) {
        const std::int32_t i = order[p];
        const Vec3 &x = sim.m_x[i], &v = sim.m_v[i], &w = sim.m_w[i];
        posr[p] = {x.x(), x.y(), x.z(), sim.m_r[i]};
        motion[p] = {v.x(), v.y(), v.z(), w.x(), w.y(), w.z(), 0.0, 0.0};
        P.f[p] = sim.m_f[i];
        P.t[p] = sim.m_t[i];
        P.m[p] = sim.m_m[i];
        P.invM[p] = sim.m_invM[i];
        P.invI[p] = sim.m_invI[i];
        P.material[p] = sim.m_material[i];
        P.flags[p] = sim.m_flags[i];
    }
}

void Simulation::Impl::scatter(Simulation& sim, int nt) const {
    const auto n = static_cast<std::int64_t>(order.size());
    const Placed& P = placed;
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::int64_t p = 0; p < n; ++p) {
        const std::int32_t i = order[p];
        sim.m_x[i] = position(p);
        sim.m_v[i] = velocity(p);
        sim.m_w[i] = angularVelocity(p);
        sim.m_f[i] = P.f[p];
        sim.m_t[i] = P.t[p];
    }
}

void Simulation::Impl::gatherModuleForces(const Simulation& sim, int nt) {
    const auto n = static_cast<std::int64_t>(order.size());
#pragma omp parallel for num_threads(nt) schedule(static)
    for (std::int64_t p = 0; p < n; ++p) {
        placed.f[p] = sim.m_f[order[p]];
        placed.t[p] = sim.m_t[order[p]];
    }
}

// ---------------------------------------------------------------------------------------------
// Diagnostics

EnergyReport Simulation::energy() const {
    EnergyReport e;
    const Impl& s = *m_impl;
    for (std::size_t i = 0; i < size(); ++i) {
        e.kineticTranslational += 0.5 * m_m[i] * m_v[i].squaredNorm();
        e.kineticRotational += 0.5 * m_inertia[i] * m_w[i].squaredNorm();
        e.gravitational -= m_m[i] * m_settings.gravity.dot(m_x[i]);
    }
    e.elasticContacts = s.elasticEnergy(*this);
    e.dissipatedFriction = s.dissFriction;
    e.dissipatedDamping = s.dissDamping;
    for (const auto& mod : m_modules) {
        const ModuleEnergy me = mod->energy();
        e.elasticModules += me.elastic;
        e.dissipatedModules += me.dissipated;
        e.suppliedModules += me.supplied;
    }
    return e;
}

Simulation::ListStats Simulation::listStats() const {
    const Impl& s = *m_impl;
    ListStats st;
    if (!s.listsValid || size() == 0) return st;
    st.pairsPerParticle = static_cast<double>(s.pairJ.size()) / static_cast<double>(size());
    st.wallCandidatesPerParticle = static_cast<double>(s.wallTri.size()) / static_cast<double>(size());
    return st;
}

std::vector<std::int32_t> Simulation::contactCounts() const {
    std::vector<std::int32_t> count(size(), 0);
    const Impl& s = *m_impl;
    if (!s.listsValid) {
        for (const auto& [i, j] : neighbourPairs(0.0)) {
            ++count[i];
            ++count[j];
        }
        return count;
    }
    for (std::size_t p = 0; p + 1 < s.pairStart.size(); ++p)
        for (std::int32_t k = s.pairStart[p]; k < s.pairStart[p + 1]; ++k) {
            const std::int32_t i = s.order[p], j = s.order[s.pairJ[k]];  // places -> particles
            const double rs = m_r[i] + m_r[j];
            if ((m_x[i] - m_x[j]).squaredNorm() < rs * rs) {
                ++count[i];
                ++count[j];
            }
        }
    return count;
}

double Simulation::coordinationNumber() const {
    const auto count = contactCounts();
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < size(); ++i) {
        if (m_flags[i] & (FlagFixed | FlagLost)) continue;
        sum += count[i];
        ++n;
    }
    return n ? sum / static_cast<double>(n) : 0.0;
}

std::size_t Simulation::wallContactCount() const {
    std::size_t n = 0;
    for (auto c : m_impl->slotCount) n += c;
    return n;
}

int Simulation::wallContacts(std::int32_t i) const {
    const Impl& s = *m_impl;
    if (static_cast<std::size_t>(i) >= s.placeOf.size()) return 0;
    const auto p = static_cast<std::size_t>(s.placeOf[i]);
    return p < s.slotCount.size() ? s.slotCount[p] : 0;
}

double Simulation::bytesPerParticle() const {
    const Impl& s = *m_impl;
    const double n = std::max<double>(1.0, static_cast<double>(size()));
    double bytes = 0.0;
    bytes += 5.0 * sizeof(Vec3) * m_x.capacity();
    bytes += 5.0 * sizeof(double) * m_r.capacity();
    bytes += 2.0 * sizeof(std::int32_t) * m_material.capacity() + m_flags.capacity();
    bytes += sizeof(Vec3) * s.xRef.capacity();
    bytes += sizeof(std::int32_t) * (s.pairStart.capacity() + s.pairJ.capacity() + s.pairI.capacity());
    bytes += sizeof(std::int32_t) * (s.pairLink.capacity() + s.blockLink.capacity() + s.linkStart.capacity() +
                                     s.linkEnd.capacity() + s.linkTarget.capacity() + s.linkSource.capacity() +
                                     s.targetStart.capacity() + s.targetLink.capacity());
    bytes += sizeof(Impl::Share) * s.shares.capacity() + sizeof(Impl::PairConst) * s.pairConst.capacity();
    bytes += sizeof(std::uint16_t) * s.pairLaw.capacity() + s.pairTouch.capacity();
    bytes += sizeof(Vec3) * s.pairShear.capacity();
    bytes += sizeof(std::int32_t) * (s.wallStart.capacity() + s.wallTri.capacity());
    bytes += sizeof(Vec3) * (s.slotNormal.capacity() + s.slotShear.capacity()) + s.slotCount.capacity();
    bytes += sizeof(double) * s.slotEnergy.capacity() + sizeof(std::uint32_t) * s.planeMask.capacity();
    for (const auto& scratch : s.touchScratch)  // the pair pass's per-thread scratch
        bytes += sizeof(std::int32_t) * scratch.k.capacity() + scratch.code.capacity() +
                 sizeof(double) * (scratch.batch.data.capacity() + scratch.batch.staged.capacity()) +
                 scratch.walls.bytes();
    bytes += sizeof(std::int32_t) * (s.cellStart.capacity() + s.cellParticles.capacity());
    const Impl::ListScratch& ls = s.listScratch;  // what a list build keeps between builds
    bytes += sizeof(std::int32_t) * (ls.oldStart.capacity() + ls.oldJ.capacity() + ls.cellOf.capacity() +
                                     ls.fill.capacity()) +
             sizeof(Vec3) * ls.oldShear.capacity() + ls.oldTouch.capacity() +
             sizeof(std::int64_t) * ls.offset.capacity() + sizeof(int) * ls.owner.capacity();
    for (const auto& buf : ls.buffers) bytes += sizeof(std::int32_t) * buf.capacity();
    bytes += sizeof(Impl::PosR) * s.posr.capacity() + sizeof(Impl::Motion) * s.motion.capacity();
    const Impl::Placed& P = s.placed;  // the engine's order and its copy of the particle arrays
    bytes += sizeof(Vec3) * (P.f.capacity() + P.t.capacity()) +
             sizeof(double) * (P.m.capacity() + P.invM.capacity() + P.invI.capacity()) +
             sizeof(std::int32_t) * (P.material.capacity() + s.order.capacity() + s.placeOf.capacity() +
                                     ls.oldPlace.capacity() + ls.newOrder.capacity() + ls.tmpInt.capacity()) +
             P.flags.capacity() + ls.tmpByte.capacity() + sizeof(Vec3) * ls.tmpVec3.capacity() +
             sizeof(double) * ls.tmpDouble.capacity() + sizeof(Impl::PosR) * ls.tmpPosR.capacity() +
             sizeof(Impl::Motion) * ls.tmpMotion.capacity();
    return bytes / n;
}

}  // namespace rockslide::dem
