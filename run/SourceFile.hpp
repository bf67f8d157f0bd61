#pragma once
// Reading the source stage's source.h5 for a run: the packed spheres (local frame), their
// parts, the monitoring points and the bond pairs, checked for presence and shape.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <vector>

#include "dem/Types.hpp"

namespace rockslide {

struct SourceParticles {
    std::vector<dem::Vec3> position;     // N, m, local frame
    std::vector<double> radius;          // N, m
    std::vector<std::int32_t> part;      // N, 1..P (the source parts, no gaps)
    std::vector<std::int32_t> monitor;   // N, 0 = not a monitor, else the monitor's 1-based number
    std::vector<std::int32_t> bondPairs; // B x 2
    double originX = 0, originY = 0;     // local frame origin in the CRS
    int epsg = 0;
    double porosity = std::numeric_limits<double>::quiet_NaN();  // of the packing; NaN when the file has none
    std::size_t size() const { return radius.size(); }
};

// Throws IoError naming the file, the dataset and "rerun the source stage".
SourceParticles readSourceFile(const std::filesystem::path& file);

}  // namespace rockslide
