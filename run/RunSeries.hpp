#pragma once
// What an avalanche run records as it goes: the series sampled every series interval, the
// full-state snapshots, and the release state. It is the part of a run that the engine's own
// checkpoint does not hold, so it is saved beside it (save/load list each array once, in
// arrays()). Flat arrays in simulation.h5's layout (sample-major; local frame, SI units).
#include <array>
#include <cstddef>
#include <filesystem>
#include <vector>

#include "run/RunMetrics.hpp"

namespace rockslide {

struct RunSeries {
    std::vector<double> time;                  // T, s
    std::vector<double> monitorVelocity;       // T x M x 3, east/north/up, m/s
    std::vector<double> monitorVelocityPaper;  // T x M x 3, the paper's X/Y/Z, m/s
    std::vector<double> broken;                // T, bonds broken so far
    std::vector<double> brokenByPart;          // T x P (P source parts)
    std::vector<double> kinetic, potential, elastic, friction, damping;  // T, J
    std::vector<double> maxSpeed, meanSpeed;   // T, m/s
    std::vector<double> front;                 // T, m along the path (RunMetrics)
    std::vector<double> partP95;               // T x P, m/s (RunMetrics)
    std::vector<double> snapshotTime;          // S, s
    std::vector<double> snapshotPosition;      // S x N x 3, m
    std::vector<double> snapshotVelocity;      // S x N x 3, m/s
    // Basal entrainment (empty when it is off): bulk volume eroded from the bed so far, the work
    // of entrainment and the energy supplied with the entrained mass (EntrainmentModule.hpp).
    std::vector<double> entrained;             // T, m^3
    std::vector<double> entrainmentWork, entrainmentSupplied;  // T, J
    std::vector<double> snapshotVolumeFactor;  // S x N, the volume a particle carries over its sphere's
    // Per part, P long. load() sets it from the checkpoint, and refuses one of another P when
    // it was sized before.
    std::vector<bool> released;
    double peakKinetic = 0.0;  // J, the largest kinetic energy sampled after the last release

    std::size_t samples() const { return time.size(); }
    // Every array above, listed once for save() and load().
    std::array<std::vector<double>*, 21> arrays();
    std::array<const std::vector<double>*, 21> arrays() const;

    void save(const std::filesystem::path& file) const;
    // Throws IoError naming the file when it is truncated or corrupt.
    void load(const std::filesystem::path& file);
};

}  // namespace rockslide
