#pragma once
// ParaView exports: particles per snapshot as .vtp with a .pvd time series (open run.pvd and
// press play), the bond network per snapshot (intact bonds as lines), and the terrain as .vtp.
// Files are written atomically (temp + rename).
#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "render/Figures.hpp"
#include "terrain/TriMesh.hpp"

namespace rockslide {

struct ParticleAttributes {
    std::vector<double> radius;  // m
    std::vector<int> part;       // 1..P
};

// Bonds between particle pairs; breakTime NaN = never broke (s).
struct BondNetwork {
    std::vector<std::array<int, 2>> pairs;
    std::vector<double> breakTime;
};

struct ParaviewFiles {
    std::filesystem::path particleSeries;  // run.pvd
    std::filesystem::path bondSeries;      // bonds.pvd (empty without bonds)
    std::vector<std::filesystem::path> files;
};

// <dir>/particles_0000.vtp ... + <dir>/run.pvd; with bonds also bonds_0000.vtp ... + bonds.pvd.
// Point arrays: radius (m), part, velocity (m/s, vector), speed (m/s).
ParaviewFiles writeParaviewSeries(const std::filesystem::path& dir,
                                  const ParticleAttributes& attributes,
                                  const std::vector<ParticleFrame>& frames,
                                  const BondNetwork& bonds = {});

// The terrain mesh with cell array surface_id and point array elevation (m).
void writeTerrainVtp(const std::filesystem::path& path, const TriMesh& mesh);

}  // namespace rockslide
