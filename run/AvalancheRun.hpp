#pragma once
// One avalanche run with staged release, over the particle engine: built from the source's
// spheres, parts and bonds and the terrain's wall mesh, settled into the walls, then run with
// each part held fixed until its release time and given its initial velocity then, sampling
// the run metrics (RunMetrics) every series interval, full-state snapshots and checkpoints
// (the engine's and RunSeries') from which a killed run resumes bit-identically.
#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dem/Simulation.hpp"
#include "dem/bonds/ParallelBondModule.hpp"
#include "dem/entrainment/EntrainmentModule.hpp"
#include "pipeline/Errors.hpp"
#include "run/RunSeries.hpp"
#include "run/SimulationFile.hpp"
#include "run/SourceFile.hpp"
#include "terrain/Polyline.hpp"

namespace rockslide {

struct AvalancheSettings {
    // Micro-parameters (SI): the linear contact law of ball-ball and ball-wall contacts.
    double density = 2720.0;            // kg/m^3
    double normalStiffness = 2e11;      // N/m
    double shearStiffness = 2e11;       // N/m
    double ballFriction = 0.35;
    double wallFriction = 0.2;
    std::map<int, double> wallFrictionBySurface;  // surface id -> friction, overriding wallFriction
    double rollingFriction = 0.0;       // mu_r of every contact
    // Velocity-weakening ball-wall friction, mu(U) = mu_w + (mu_s - mu_w) / (1 + U / U_w) with
    // mu_s the surface's friction (Lucas, Mangeney & Ampuero 2014, Nat. Commun. 5:3417); also
    // ball-ball (mu_s = ballFriction) when ballWeakFriction >= 0.
    bool velocityWeakening = false;
    double weakFriction = 0.1;          // mu_w of ball-wall contacts
    double weakeningSpeed = 4.0;        // U_w, m/s
    double ballWeakFriction = -1.0;     // mu_w of ball-ball contacts; < 0: they stay Coulomb
    // Friction per wall triangle (a friction map sampled onto the mesh), overriding the
    // surfaces' mu (the mu_s of velocity weakening); empty: none.
    std::vector<double> wallFrictionPerTriangle;
    bool lockRotation = false;
    double restitution = 0.5;
    dem::ParallelBondParams bonds;
    // Basal entrainment (dem/entrainment/EntrainmentModule.hpp), on when
    // entrainment.growthRatePerM > 0: the law's parameters and the erodible layer.
    dem::EntrainmentParams entrainment;
    dem::ErodibleLayer erodibleLayer;
    bool entrainmentOn() const { return entrainment.growthRatePerM > 0.0; }
    // The engine.
    double timestepSafety = 0.2;        // fraction of the critical timestep
    // Steps between two derivations of the timestep from the state (dem::SimulationSettings::
    // timestepUpdateInterval: the bonds intact and the contacts touching then); 0: the start's
    // timestep throughout. Not during settling.
    std::int64_t timestepUpdateInterval = 0;
    int threads = 0;                    // 0: the OpenMP default
    double maxSpeed = 400.0;            // m/s, a faster particle is an error
    // Staged release of the source parts 1..P: one entry per part (index part - 1).
    std::vector<double> releaseTime{0.0, 5.0, 10.0};  // s
    std::vector<dem::Vec3> releaseVelocity = std::vector<dem::Vec3>(3, dem::Vec3::Zero());  // m/s at release, east/north/up
    double frameYAzimuthDeg = 320.0;    // of the paper frame's +Y (the recorded paper-frame monitor velocities)
    // Schedule.
    double endTime = 115.0;             // s
    double seriesInterval = 0.1;        // s
    double snapshotInterval = 5.0;      // s
    double checkpointInterval = 5.0;    // s of simulated time
    double stopSpeed = 0.5;             // m/s, RunMetrics' part stop time
    double stopKineticFraction = 1e-4;  // stop when kinetic energy < this x its peak (0: never)
    // Stop once every part has had its stop time (RunMetrics' partStopTime) at least this long
    // ago (0: never).
    double stopHold = 0.0;              // s
    std::int64_t settleSteps = 1000;
    // Guard rails: settling may move a sphere by at most this many of its radii, and a run may
    // lose (particles that leave the simulation box) at most this fraction of its particles.
    double maxSettleMoveRadii = 3.0;
    double maxLostFraction = 0.05;
};

// A run stopped by a guard rail. `causes` are the AvalancheSettings fields that most likely
// caused it (e.g. "normalStiffness"), for the caller to name in its own terms.
class RunGuardError : public Error {
public:
    RunGuardError(const std::string& message, std::vector<std::string> causes)
        : Error(message), m_causes(std::move(causes)) {}
    const std::vector<std::string>& causes() const { return m_causes; }

private:
    std::vector<std::string> m_causes;
};

struct SettleReport {
    std::size_t lifted = 0;   // spheres whose centre was below the mesh, lifted onto it
    double largestMove = 0;   // m, the largest displacement of a sphere while settling
    double largestMoveRadii = 0;  // the largest displacement in the sphere's own radii
};

// The headline numbers of a finished run.
struct RunSummary {
    double peakSpeed = 0, peakSpeedTime = 0;            // m/s, s (of /series/max_speed)
    std::vector<double> partStopTime;                   // s, per part; NaN while still moving
    std::size_t bonds = 0, bondsBroken = 0, bondsBrokenTension = 0;
    double bondsBrokenFraction20s = 0;                  // broken by t = 20 s / all bonds
    std::size_t particlesLost = 0;
    double simulatedTime = 0, timestep = 0;             // s
    std::int64_t steps = 0;
    double finalFront = 0;                              // m along the path
    // The speed of the last run() call (a resumed run: since the resume): its wall time, the
    // steps it took, particles (fixed ones included) x steps / wall time, the engine's threads
    // and neighbour list builds then.
    double loopSeconds = 0;
    std::int64_t loopSteps = 0;
    double particleStepsPerSecond = 0;
    int threads = 0;
    std::int64_t neighbourRebuilds = 0;
};

class AvalancheRun {
public:
    // `path` is the travel path in the local frame (the front is measured along it; may be empty).
    // Throws Error when the source's part ids are not 1..P without gaps, or the settings' release
    // times or velocities are not P long.
    AvalancheRun(SourceParticles source, dem::WallMesh mesh, Polyline path, AvalancheSettings settings);
    ~AvalancheRun();

    // True when `dir` holds a run's checkpoint (the engine's and the series').
    static bool hasCheckpoint(const std::filesystem::path& dir);

    // The timestep the run will use (the engine with the bonds, at the current positions), and
    // the steps a fresh run takes: settling plus end time / timestep.
    double runTimestep() const;
    std::int64_t estimatedSteps() const;

    // Settles the packed source into the walls (before start(), on a fresh run only): lifts
    // centres below the mesh onto it, then steepest descent without bonds. Throws
    // RunGuardError when a sphere moves by more than maxSettleMoveRadii of its radii.
    SettleReport settle();

    // Builds the engine with the bonds at the current positions and resumes from the checkpoint
    // in `checkpointDir` if there is one (returns true), else releases what is due at t = 0 and
    // takes the first sample and snapshot. Checkpoints are written there from now on.
    bool start(const std::filesystem::path& checkpointDir);

    // Runs to the end time, or until the mass has stopped; `progress(t)` after each sample.
    // Series samples are taken at the first step with t >= k * seriesInterval, snapshots at
    // the first step with t >= k * snapshotInterval (so their times are late by less than one
    // step and the error never accumulates), and one at the end. Throws RunGuardError when more
    // than maxLostFraction of the particles have left the simulation box.
    void run(const std::function<void(double)>& progress = {});

    bool stoppedEarly() const { return m_stoppedEarly; }
    const RunSeries& series() const { return m_series; }
    const dem::Simulation& engine() const { return *m_sim; }
    const dem::ParallelBonds& bonds() const { return m_bonds->bonds(); }
    const dem::EntrainmentModule* entrainment() const { return m_entrainment; }  // null when off
    const AvalancheSettings& settings() const { return m_settings; }
    int parts() const { return m_parts; }  // P, the source's parts
    RunSummary summary() const;
    // Everything simulation.h5 holds, for writeSimulationFile.
    SimulationFile toFile() const;

private:
    std::unique_ptr<dem::Simulation> buildEngine(const std::vector<dem::Vec3>& at) const;
    void addBonds(dem::Simulation& sim);
    void checkLost() const;
    // Every part has its stop time, `hold` or more before now.
    bool partsStoppedFor(double hold) const;
    void releaseDue();
    void record();
    void snapshot();
    void saveCheckpoint() const;

    SourceParticles m_source;  // positions: settled ones after settle()
    dem::WallMesh m_mesh;
    Polyline m_path;
    AvalancheSettings m_settings;
    int m_parts = 0;
    std::vector<std::int32_t> m_monitorIds, m_monitorPart;  // in monitor order
    std::unique_ptr<dem::Simulation> m_sim;
    dem::ParallelBondModule* m_bonds = nullptr;  // owned by m_sim
    dem::EntrainmentModule* m_entrainment = nullptr;  // owned by m_sim; null when off
    RunSeries m_series;
    std::filesystem::path m_checkpointDir;
    bool m_stoppedEarly = false;
    double m_loopSeconds = 0;
    std::int64_t m_loopSteps = 0, m_loopRebuilds = 0;
};

}  // namespace rockslide
