#pragma once
// simulation.h5, the simulate stage's output (CONTRACTS.md): its one writer and its one reader
// (used by the analyse and render stages). Every dataset as a flat array in the file's layout
// (local frame, SI units); the reader checks presence and shape, and optional datasets come
// back empty.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rockslide {

class Hdf5File;
struct Provenance;

// Helpers of the stages' readers: a dataset that must be there (IoError naming the file, the
// dataset and `fix` otherwise), and a JSON file (IoError naming it when it does not parse).
std::vector<double> requiredDoubles(const Hdf5File& h, const std::string& dataset, const std::string& fix);
std::vector<std::int32_t> requiredInts(const Hdf5File& h, const std::string& dataset, const std::string& fix);
nlohmann::json readJsonFile(const std::filesystem::path& file);

struct SimulationFile {
    std::filesystem::path file;
    double originX = 0, originY = 0;  // local frame origin, CRS (root attributes)
    int epsg = 0;                     // 0: the file has no "epsg" attribute
    std::vector<double> radius;              // N
    std::vector<std::int32_t> part;          // N, 1..P (the source's parts, no gaps)
    std::vector<double> snapshotTime;        // S
    std::vector<double> snapshotPosition;    // S x N x 3
    std::vector<double> snapshotVelocity;    // S x N x 3
    std::vector<double> snapshotVolumeFactor;  // S x N: volume carried over the sphere's (optional: entrainment)
    std::vector<double> seriesTime;          // T (every 0.1 s)
    std::vector<double> maxSpeed, meanSpeed;  // T
    std::vector<double> frontPosition;       // T, m along the path (optional)
    std::vector<double> partSpeedP95;        // T x P (optional)
    std::vector<std::int32_t> monitorPart;   // M
    std::vector<double> monitorVelocity;     // T x M x 3, east/north/up
    std::vector<double> monitorVelocityPaper;  // T x M x 3, the paper's frame (optional)
    double frameYAzimuthDeg = 0;             // of the paper frame's +Y; NaN when absent
    double timestep = 0;                     // s; NaN when absent
    std::vector<double> density;             // N, kg/m^3 (optional)
    std::vector<std::int32_t> monitorIds;    // M, particle index of each monitor (optional)
    std::vector<double> kineticEnergy, potentialEnergy, elasticEnergy;  // T, J (optional)
    std::vector<double> dissipatedFriction, dissipatedDamping;          // T, J (optional)
    // Basal entrainment (optional: absent when it is off): bulk volume eroded so far, its work
    // and the energy supplied with the entrained mass.
    std::vector<double> entrainedVolume;                                // T, m^3
    std::vector<double> entrainmentWork, entrainmentSupplied;           // T, J
    std::vector<double> brokenBonds;         // T
    std::vector<double> brokenBondsByPart;   // T x P (optional)
    std::vector<std::int32_t> bondPairs;     // B x 2 (optional)
    std::vector<double> bondBreakTime;       // B, NaN = intact (optional)
    std::vector<std::int32_t> bondBreakMode; // B, dem::BondMode (optional)
    std::vector<double> partReleaseTime;     // P, s, per part (optional)
    std::vector<double> partStopTime;        // P, s, RunMetrics' part stop time, NaN: moving (optional)
    double stopSpeed = 0;                    // m/s, the stop speed of partStopTime; NaN when absent

    int parts = 0;                           // P: the largest part id (set by the reader)

    std::size_t particles() const { return radius.size(); }
    std::size_t snapshots() const { return snapshotTime.size(); }
};

// Throws IoError naming the file and the dataset (and "rerun simulate") when a required
// dataset or attribute is missing or the shapes disagree.
SimulationFile readSimulationFile(const std::filesystem::path& file);

// Writes every dataset of `s` (all of them, the optional ones included) and the provenance.
void writeSimulationFile(const std::filesystem::path& file, const SimulationFile& s, const Provenance& provenance);

}  // namespace rockslide
