#include "run/AvalancheRun.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "dem/MeshSurface.hpp"
#include "pipeline/Log.hpp"
#include "terrain/PaperFrame.hpp"
#include "terrain/TriMesh.hpp"

namespace rockslide {

namespace {

constexpr std::int32_t kBallMaterial = 0;
// The wall material of surface id s is kFirstWallMaterial + s (s < kSurfaceIdCount), so each
// terrain surface can have its own ball-wall law.
constexpr std::int32_t kFirstWallMaterial = 10;
const char* const kEngineCheckpoint = "simulation.ckpt";
const char* const kSeriesCheckpoint = "recorder.bin";

}  // namespace

AvalancheRun::AvalancheRun(SourceParticles source, dem::WallMesh mesh, Polyline path, AvalancheSettings settings)
    : m_source(std::move(source)), m_mesh(std::move(mesh)), m_path(std::move(path)), m_settings(std::move(settings)) {
    m_parts = sourcePartCount(m_source.part);
    if (m_settings.releaseTime.size() != static_cast<std::size_t>(m_parts) ||
        m_settings.releaseVelocity.size() != static_cast<std::size_t>(m_parts))
        throw Error(fmt::format("the source has {} part(s) but the run has {} release time(s) and {} release "
                                "velocit(ies): one of each per part",
                                m_parts, m_settings.releaseTime.size(), m_settings.releaseVelocity.size()));
    std::vector<std::pair<int, std::int32_t>> monitors;
    for (std::size_t i = 0; i < m_source.size(); ++i)
        if (m_source.monitor[i] > 0) monitors.emplace_back(m_source.monitor[i], static_cast<std::int32_t>(i));
    std::sort(monitors.begin(), monitors.end());
    for (const auto& [k, i] : monitors) {
        m_monitorIds.push_back(i);
        m_monitorPart.push_back(m_source.part[i]);
    }
}

AvalancheRun::~AvalancheRun() = default;

bool AvalancheRun::hasCheckpoint(const std::filesystem::path& dir) {
    return std::filesystem::exists(dir / kEngineCheckpoint) && std::filesystem::exists(dir / kSeriesCheckpoint);
}

std::unique_ptr<dem::Simulation> AvalancheRun::buildEngine(const std::vector<dem::Vec3>& at) const {
    const AvalancheSettings& o = m_settings;
    dem::SimulationSettings engine;
    engine.timestepSafety = o.timestepSafety;
    engine.timestepUpdateInterval = o.timestepUpdateInterval;
    engine.threads = o.threads;
    engine.maxSpeed = o.maxSpeed;
    engine.lostPolicy = dem::LostPolicy::Freeze;
    dem::Vec3 lo = dem::Vec3::Constant(1e300), hi = dem::Vec3::Constant(-1e300);
    for (const dem::Vec3& v : m_mesh.vertices) {
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
    }
    // The box a particle may not leave: the mesh's footprint, from 200 m below its lowest point
    // to 2 km above its highest.
    engine.domainMin = lo - dem::Vec3(0, 0, 200);
    engine.domainMax = hi + dem::Vec3(0, 0, 2000);
    auto sim = std::make_unique<dem::Simulation>(engine);
    const std::size_t n = m_source.size();
    sim->reserve(n);
    for (std::size_t i = 0; i < n; ++i) sim->addParticle(at[i], m_source.radius[i], o.density, kBallMaterial, m_source.part[i]);
    auto ballBall = dem::ContactLaw::linear(o.normalStiffness, o.shearStiffness, o.ballFriction, o.restitution);
    ballBall.rollingFriction = o.rollingFriction;
    if (o.velocityWeakening && o.ballWeakFriction >= 0.0)
        ballBall = ballBall.withVelocityWeakening(o.ballWeakFriction, o.weakeningSpeed);
    sim->setContactLaw(kBallMaterial, kBallMaterial, ballBall);
    for (int sid = 0; sid < kSurfaceIdCount; ++sid) {
        const auto it = o.wallFrictionBySurface.find(sid);
        const double mu = it == o.wallFrictionBySurface.end() ? o.wallFriction : it->second;
        auto ballWall = dem::ContactLaw::linear(o.normalStiffness, o.shearStiffness, mu, o.restitution);
        ballWall.rollingFriction = o.rollingFriction;
        if (o.velocityWeakening) ballWall = ballWall.withVelocityWeakening(o.weakFriction, o.weakeningSpeed);
        sim->setContactLaw(kBallMaterial, kFirstWallMaterial + sid, ballWall);
        sim->setSurfaceMaterial(sid, kFirstWallMaterial + sid);
    }
    sim->setWallMesh(m_mesh);
    if (!o.wallFrictionPerTriangle.empty()) sim->setWallFriction(o.wallFrictionPerTriangle);
    if (o.lockRotation)
        for (std::size_t i = 0; i < n; ++i) sim->setRotationLocked(static_cast<std::int32_t>(i), true);
    return sim;
}

// The pack was made on the DEM grid, the walls are a simplified TIN (and the pit walls of the
// removed source are steep), so some spheres start inside the walls. Steepest descent
// (velocities zeroed after every step, no bonds) pushes them out without launching them; the
// avalanche then starts at t = 0 in a fresh engine from the settled positions, with the bonds
// installed force-free on that geometry.
SettleReport AvalancheRun::settle() {
    SettleReport r;
    std::vector<dem::Vec3>& x = m_source.position;
    // A centre below the terrain would be pushed out on the wrong side of the two-sided wall and
    // fall through the terrain: lift such spheres onto the surface first; settling separates them.
    r.lifted = dem::MeshSurface(m_mesh).liftCentresAbove(x, m_source.radius, 0.0);
    if (r.lifted > 0) log::info("simulate: lifted {} sphere(s) whose centre was below the terrain mesh onto it", r.lifted);
    if (m_settings.settleSteps <= 0) return r;
    const std::vector<dem::Vec3> before = x;
    auto settling = buildEngine(x);
    settling->settings().maxSpeed = std::numeric_limits<double>::infinity();
    settling->settings().timestepUpdateInterval = 0;
    for (std::int64_t k = 0; k < m_settings.settleSteps; ++k) {
        settling->run(1);
        for (auto& v : settling->velocities()) v.setZero();
        for (auto& w : settling->angularVelocities()) w.setZero();
    }
    std::size_t worst = 0;
    double worstRadii = 0.0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        const double move = (settling->positions()[i] - before[i]).norm();
        r.largestMove = std::max(r.largestMove, move);
        // NaN (a sphere shot to infinity) counts as the worst, and stays so.
        const double radii = move / m_source.radius[i];
        if (!std::isnan(worstRadii) && (std::isnan(radii) || radii > worstRadii)) {
            worstRadii = radii;
            worst = i;
        }
        x[i] = settling->positions()[i];
    }
    r.largestMoveRadii = worstRadii;
    log::info("simulate: settled the source into the walls in {} steps (largest move {:.2f} m, {:.2f} radii)",
              m_settings.settleSteps, r.largestMove, worstRadii);
    // Settling only separates overlaps (a fraction of a radius); a sphere that travels several
    // radii fell through the walls or was shot out of them: the contacts cannot hold it.
    if (!(worstRadii <= m_settings.maxSettleMoveRadii))
        throw RunGuardError(fmt::format("settling the source moved particle {} by {:.6g} m ({:.3g} of its radii, more "
                                        "than the allowed {:.3g}): the contacts cannot hold the spheres on the terrain "
                                        "(contact stiffness too low for their weight?)",
                                        worst, (x[worst] - before[worst]).norm(), worstRadii,
                                        m_settings.maxSettleMoveRadii),
                            {"normalStiffness", "density", "maxSettleMoveRadii"});
    return r;
}

void AvalancheRun::addBonds(dem::Simulation& sim) {
    auto bondModule = std::make_unique<dem::ParallelBondModule>(m_settings.bonds);
    const auto& pairs = m_source.bondPairs;
    for (std::size_t k = 0; k + 1 < pairs.size(); k += 2) bondModule->addBond(sim, pairs[k], pairs[k + 1]);
    m_bonds = bondModule.get();
    sim.addModule(std::move(bondModule));
}

double AvalancheRun::runTimestep() const {
    auto sim = buildEngine(m_source.position);
    auto bondModule = std::make_unique<dem::ParallelBondModule>(m_settings.bonds);
    const auto& pairs = m_source.bondPairs;
    for (std::size_t k = 0; k + 1 < pairs.size(); k += 2) bondModule->addBond(*sim, pairs[k], pairs[k + 1]);
    sim->addModule(std::move(bondModule));
    return sim->timestep();
}

std::int64_t AvalancheRun::estimatedSteps() const {
    const double steps = std::ceil(m_settings.endTime / runTimestep()) + static_cast<double>(m_settings.settleSteps);
    return steps < 9e18 ? static_cast<std::int64_t>(steps) : std::numeric_limits<std::int64_t>::max();
}

bool AvalancheRun::start(const std::filesystem::path& checkpointDir) {
    m_checkpointDir = checkpointDir;
    m_sim = buildEngine(m_source.position);
    addBonds(*m_sim);
    m_entrainment = nullptr;
    if (m_settings.entrainmentOn()) {  // after the bonds: the modules' order is the checkpoint's
        auto mod = std::make_unique<dem::EntrainmentModule>(m_settings.entrainment, m_settings.erodibleLayer);
        m_entrainment = mod.get();
        m_sim->addModule(std::move(mod));
    }
    for (int g = 1; g <= m_parts; ++g) m_sim->setGroupFixed(g, true);
    m_series = RunSeries{};
    m_series.released.assign(static_cast<std::size_t>(m_parts), false);
    m_stoppedEarly = false;
    if (hasCheckpoint(checkpointDir)) {
        m_sim->loadCheckpoint(checkpointDir / kEngineCheckpoint);
        m_series.load(checkpointDir / kSeriesCheckpoint);
        for (int g = 0; g < m_parts; ++g)
            if (m_series.released[static_cast<std::size_t>(g)]) m_sim->setGroupFixed(g + 1, false);
        log::info("simulate: resumed at t = {:.2f} s", m_sim->time());
        return true;
    }
    releaseDue();
    record();
    snapshot();
    return false;
}

void AvalancheRun::saveCheckpoint() const {
    m_sim->saveCheckpoint(m_checkpointDir / kEngineCheckpoint);
    m_series.save(m_checkpointDir / kSeriesCheckpoint);
}

void AvalancheRun::checkLost() const {
    const std::size_t lost = m_sim->lostCount(), n = m_source.size();
    if (static_cast<double>(lost) <= m_settings.maxLostFraction * static_cast<double>(n)) return;
    throw RunGuardError(fmt::format("at t = {:.6g} s, {} of {} particles ({:.3g} %) have left the simulation box, more "
                                    "than the allowed {:.3g} %: they fell through the terrain mesh (contact stiffness "
                                    "too low for their weight, or a timestep too large for it) or were thrown out",
                                    m_sim->time(), lost, n, 100.0 * static_cast<double>(lost) / static_cast<double>(n),
                                    100.0 * m_settings.maxLostFraction),
                        {"normalStiffness", "timestepSafety", "maxLostFraction"});
}

void AvalancheRun::releaseDue() {
    dem::Simulation& sim = *m_sim;
    for (int g = 0; g < m_parts; ++g) {
        const auto k = static_cast<std::size_t>(g);
        if (!m_series.released[k] && sim.time() >= m_settings.releaseTime[k] - 1e-9) {
            sim.setGroupFixed(g + 1, false);
            auto vel = sim.velocities();
            for (std::size_t i = 0; i < m_source.size(); ++i)
                if (m_source.part[i] == g + 1) vel[i] = m_settings.releaseVelocity[k];
            m_series.released[k] = true;
            log::info("simulate: part {} released at t = {:.2f} s", g + 1, sim.time());
        }
    }
}

void AvalancheRun::record() {
    const dem::Simulation& sim = *m_sim;
    RunSeries& s = m_series;
    const double t = sim.time();
    const auto vel = sim.velocities();
    const std::size_t n = m_source.size();
    s.time.push_back(t);
    for (const std::int32_t id : m_monitorIds) {
        const dem::Vec3& v = vel[id];
        const dem::Vec3 vp = localToPaper(v, m_settings.frameYAzimuthDeg);
        for (int d = 0; d < 3; ++d) {
            s.monitorVelocity.push_back(v[d]);
            s.monitorVelocityPaper.push_back(vp[d]);
        }
    }
    const auto& bs = m_bonds->bonds();
    std::vector<double> byPart(static_cast<std::size_t>(m_parts), 0.0);
    for (const auto& b : bs.bonds())
        if (b.mode != dem::BondMode::Intact) byPart[static_cast<std::size_t>(std::clamp(m_source.part[b.a], 1, m_parts) - 1)] += 1;
    s.broken.push_back(static_cast<double>(bs.brokenCount()));
    for (double c : byPart) s.brokenByPart.push_back(c);
    const dem::EnergyReport en = sim.energy();
    s.kinetic.push_back(en.kinetic());
    s.potential.push_back(en.gravitational);
    s.elastic.push_back(en.elastic());
    s.friction.push_back(en.dissipatedFriction);
    // The work of entrainment has its own series; the other modules' dissipation (bond
    // breakage) stays in damping's (x - 0.0 is x when entrainment is off).
    const double entrainmentWork = m_entrainment ? m_entrainment->captureLoss() : 0.0;
    s.damping.push_back(en.dissipatedDamping + (en.dissipatedModules - entrainmentWork));
    if (m_entrainment) {
        s.entrained.push_back(m_entrainment->entrainedVolume());
        s.entrainmentWork.push_back(entrainmentWork);
        s.entrainmentSupplied.push_back(m_entrainment->suppliedEnergy());
    }
    std::vector<double> speeds(n);
    double vmax = 0.0, vsum = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        speeds[i] = vel[i].norm();
        vmax = std::max(vmax, speeds[i]);
        vsum += speeds[i];
    }
    s.maxSpeed.push_back(vmax);
    s.meanSpeed.push_back(vsum / static_cast<double>(n));
    s.front.push_back(frontPosition(sim.positions(), m_path));
    for (double q : partSpeedP95(speeds, m_source.part, m_parts)) s.partP95.push_back(q);
    const double lastRelease = *std::max_element(m_settings.releaseTime.begin(), m_settings.releaseTime.end());
    if (t > lastRelease) s.peakKinetic = std::max(s.peakKinetic, en.kinetic());
}

void AvalancheRun::snapshot() {
    const dem::Simulation& sim = *m_sim;
    m_series.snapshotTime.push_back(sim.time());
    for (std::size_t i = 0; i < m_source.size(); ++i)
        for (int d = 0; d < 3; ++d) {
            m_series.snapshotPosition.push_back(sim.positions()[i][d]);
            m_series.snapshotVelocity.push_back(sim.velocities()[i][d]);
        }
    if (m_entrainment)
        for (std::size_t i = 0; i < m_source.size(); ++i) {
            const auto id = static_cast<std::int32_t>(i);
            m_series.snapshotVolumeFactor.push_back(sim.masses()[i] / m_entrainment->initialMass(sim, id));
        }
}

void AvalancheRun::run(const std::function<void(double)>& progress) {
    dem::Simulation& sim = *m_sim;
    RunSeries& s = m_series;
    const AvalancheSettings& o = m_settings;
    const double lastRelease = *std::max_element(o.releaseTime.begin(), o.releaseTime.end());
    double nextCheckpoint = (std::floor(sim.time() / o.checkpointInterval) + 1) * o.checkpointInterval;
    // runUntil(t) stops at the first step at or after t; "at" within a billionth of a step.
    const auto reached = [&](double t) { return sim.time() >= t - 1e-9 * sim.timestep(); };
    const auto clock0 = std::chrono::steady_clock::now();
    const std::int64_t step0 = sim.step(), rebuilds0 = sim.neighbourRebuilds();
    while (sim.time() < o.endTime - 1e-9) {
        // Series samples and snapshots on fixed grids k * interval (not last time + interval),
        // so a run resumed from a checkpoint, or one with another end time, steps identically,
        // and a late sample does not delay the next. Releases fall on the series boundaries
        // (the first boundary at or after the release time).
        const double target = std::min(o.endTime, static_cast<double>(s.samples()) * o.seriesInterval);
        const double snapshotDue = static_cast<double>(s.snapshotTime.size()) * o.snapshotInterval;
        if (snapshotDue < target - 1e-9 && !reached(snapshotDue)) {
            // A snapshot between two samples (an interval that is not a multiple of the series
            // interval); one that coincides with a sample, to rounding, is taken with it.
            sim.runUntil(snapshotDue);
            snapshot();
            continue;
        }
        sim.runUntil(target);
        releaseDue();
        record();
        if (reached(snapshotDue)) snapshot();
        checkLost();
        if (progress) progress(sim.time());
        if (sim.time() >= nextCheckpoint) {
            saveCheckpoint();
            nextCheckpoint += o.checkpointInterval;
        }
        if (o.stopHold > 0 && sim.time() > lastRelease && partsStoppedFor(o.stopHold)) {
            m_stoppedEarly = true;
            break;
        }
        if (o.stopKineticFraction > 0 && sim.time() > lastRelease + 5.0 && s.peakKinetic > 0 &&
            s.kinetic.back() < o.stopKineticFraction * s.peakKinetic) {
            m_stoppedEarly = true;
            break;
        }
    }
    if (s.snapshotTime.back() < sim.time() - 1e-9) snapshot();
    m_loopSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count();
    m_loopSteps = sim.step() - step0;
    m_loopRebuilds = sim.neighbourRebuilds() - rebuilds0;
}

bool AvalancheRun::partsStoppedFor(double hold) const {
    const RunSeries& s = m_series;
    for (int g = 0; g < m_parts; ++g) {
        // NaN (still moving, or never moved) compares false: no stop.
        const double t = partStopTime(s.time, s.partP95, g + 1, m_settings.releaseTime[static_cast<std::size_t>(g)],
                                      m_settings.stopSpeed);
        if (!(t <= m_sim->time() - hold + 1e-9)) return false;
    }
    return true;
}

RunSummary AvalancheRun::summary() const {
    const RunSeries& s = m_series;
    const auto& bs = m_bonds->bonds();
    RunSummary r;
    const auto peak = std::max_element(s.maxSpeed.begin(), s.maxSpeed.end());
    r.peakSpeed = *peak;
    r.peakSpeedTime = s.time[static_cast<std::size_t>(peak - s.maxSpeed.begin())];
    for (int g = 0; g < m_parts; ++g)
        r.partStopTime.push_back(
            partStopTime(s.time, s.partP95, g + 1, m_settings.releaseTime[static_cast<std::size_t>(g)], m_settings.stopSpeed));
    r.bonds = bs.size();
    r.bondsBroken = bs.brokenCount();
    std::size_t by20 = 0;
    for (const auto& b : bs.bonds()) {
        if (b.mode != dem::BondMode::Intact && b.breakTime <= 20.0) ++by20;
        r.bondsBrokenTension += b.mode == dem::BondMode::Tension;
    }
    r.bondsBrokenFraction20s = bs.size() ? static_cast<double>(by20) / static_cast<double>(bs.size()) : 0.0;
    r.particlesLost = m_sim->lostCount();
    r.simulatedTime = m_sim->time();
    r.timestep = m_sim->timestep();
    r.steps = m_sim->step();
    r.finalFront = s.front.back();
    r.loopSeconds = m_loopSeconds;
    r.loopSteps = m_loopSteps;
    r.particleStepsPerSecond =
        m_loopSeconds > 0 ? static_cast<double>(m_sim->size()) * static_cast<double>(m_loopSteps) / m_loopSeconds : 0.0;
    r.threads = m_sim->threads();
    r.neighbourRebuilds = m_loopRebuilds;
    return r;
}

SimulationFile AvalancheRun::toFile() const {
    const RunSeries& s = m_series;
    const std::size_t n = m_source.size();
    SimulationFile f;
    f.originX = m_source.originX;
    f.originY = m_source.originY;
    f.epsg = m_source.epsg;
    f.frameYAzimuthDeg = m_settings.frameYAzimuthDeg;
    f.timestep = m_sim->timestep();
    f.radius = m_source.radius;
    f.part = m_source.part;
    f.density.assign(n, m_settings.density);
    f.monitorIds = m_monitorIds;
    f.monitorPart = m_monitorPart;
    f.snapshotTime = s.snapshotTime;
    f.snapshotPosition = s.snapshotPosition;
    f.snapshotVelocity = s.snapshotVelocity;
    f.snapshotVolumeFactor = s.snapshotVolumeFactor;
    f.entrainedVolume = s.entrained;
    f.entrainmentWork = s.entrainmentWork;
    f.entrainmentSupplied = s.entrainmentSupplied;
    for (const auto& b : m_bonds->bonds().bonds()) {
        f.bondPairs.push_back(b.a);
        f.bondPairs.push_back(b.b);
        f.bondBreakMode.push_back(static_cast<std::int32_t>(b.mode));
        f.bondBreakTime.push_back(b.mode == dem::BondMode::Intact ? std::numeric_limits<double>::quiet_NaN() : b.breakTime);
    }
    f.seriesTime = s.time;
    f.monitorVelocity = s.monitorVelocity;
    f.monitorVelocityPaper = s.monitorVelocityPaper;
    f.brokenBonds = s.broken;
    f.brokenBondsByPart = s.brokenByPart;
    f.kineticEnergy = s.kinetic;
    f.potentialEnergy = s.potential;
    f.elasticEnergy = s.elastic;
    f.dissipatedFriction = s.friction;
    f.dissipatedDamping = s.damping;
    f.maxSpeed = s.maxSpeed;
    f.meanSpeed = s.meanSpeed;
    f.frontPosition = s.front;
    f.partSpeedP95 = s.partP95;
    f.partReleaseTime.assign(m_settings.releaseTime.begin(), m_settings.releaseTime.end());
    const RunSummary r = summary();
    f.partStopTime = r.partStopTime;
    f.stopSpeed = m_settings.stopSpeed;
    return f;
}

}  // namespace rockslide
