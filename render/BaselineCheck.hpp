#pragma once
// Comparison of a rendered figure with the committed baselines (tests/image/baselines/):
// name.png and alternates name_1.png, name_2.png, ... A missing baseline fails and writes a
// candidate; a failed comparison writes the test image and a diff image next to each other.
// Baselines are only replaced when ROCKSLIDE_UPDATE_BASELINES=1 is set explicitly.
#include <filesystem>
#include <string>

#include "render/ImageCompare.hpp"
#include "render/RgbImage.hpp"

namespace rockslide {

struct BaselineResult {
    bool passed = false;
    std::string message;                 // what happened, with the paths written
    std::filesystem::path bestBaseline;  // the closest baseline (empty if none)
    ImageDifference best;                // the comparison with it
};

// `outputDir` receives <name>.test.png and <name>.diff.png on failure, or <name>.png as a
// candidate when there is no baseline.
BaselineResult checkAgainstBaselines(const std::string& name, const RgbImage& image,
                                     const std::filesystem::path& baselineDir,
                                     const std::filesystem::path& outputDir,
                                     const ImageTolerance& tolerance);

}  // namespace rockslide
