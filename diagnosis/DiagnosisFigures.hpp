#pragma once
// The diagnosis's figures (docs/diagnosis.md), through the render library's off-screen path:
// figures/residual_maps.png (before and after over the hillshade; with a thickness raster only),
// figures/mass_along_path.png, figures/candidates.png.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "diagnosis/Diagnosis.hpp"

namespace rockslide {

// Writes the figures into `dir` (created), each PNG carrying `provenance` as text chunks;
// returns the files written.
std::vector<std::filesystem::path> writeDiagnosisFigures(const DiagnosisResult& result, const Raster& dem,
                                                         const std::filesystem::path& dir,
                                                         const std::map<std::string, std::string>& provenance);

}  // namespace rockslide
