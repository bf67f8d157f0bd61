#include "render/BaselineCheck.hpp"

#include <cstdlib>
#include <cstring>
#include <sstream>
#include <vector>

#include "pipeline/Errors.hpp"
#include "render/PngFile.hpp"

namespace rockslide {

namespace {

bool updateRequested() {
    const char* v = std::getenv("ROCKSLIDE_UPDATE_BASELINES");
    return v && std::strcmp(v, "1") == 0;
}

std::vector<std::filesystem::path> baselinesFor(const std::string& name,
                                                const std::filesystem::path& dir) {
    std::vector<std::filesystem::path> out;
    if (std::filesystem::exists(dir / (name + ".png"))) out.push_back(dir / (name + ".png"));
    for (int i = 1; i < 100; ++i) {
        const auto p = dir / (name + "_" + std::to_string(i) + ".png");
        if (!std::filesystem::exists(p)) break;
        out.push_back(p);
    }
    return out;
}

}  // namespace

BaselineResult checkAgainstBaselines(const std::string& name, const RgbImage& image,
                                     const std::filesystem::path& baselineDir,
                                     const std::filesystem::path& outputDir,
                                     const ImageTolerance& tolerance) {
    BaselineResult r;
    std::filesystem::create_directories(outputDir);
    const auto baselines = baselinesFor(name, baselineDir);

    if (updateRequested()) {
        // Explicit request only: replace the primary baseline (alternates are left alone).
        std::filesystem::create_directories(baselineDir);
        writePng(baselineDir / (name + ".png"), image);
        r.passed = true;
        r.message = "baseline written (ROCKSLIDE_UPDATE_BASELINES=1): " +
                    (baselineDir / (name + ".png")).string();
        return r;
    }
    if (baselines.empty()) {
        const auto candidate = outputDir / (name + ".png");
        writePng(candidate, image);
        r.message = "no baseline " + (baselineDir / (name + ".png")).string() +
                    "; candidate written to " + candidate.string() +
                    " (look at it, then copy it there or rerun with ROCKSLIDE_UPDATE_BASELINES=1)";
        return r;
    }
    bool first = true;
    for (const auto& b : baselines) {
        const RgbImage base = readPng(b);
        ImageDifference d = compareImages(image, base, tolerance.channelThreshold);
        if (first ||
            (d.sameSize && (!r.best.sameSize || d.differentPixels < r.best.differentPixels))) {
            r.best = std::move(d);
            r.bestBaseline = b;
            first = false;
        }
        if (r.best.within(tolerance) && r.bestBaseline == b) break;
    }
    std::ostringstream msg;
    if (!r.best.sameSize) {
        msg << name << ": image size " << image.width << "x" << image.height
            << " differs from baseline " << r.bestBaseline.string();
    } else {
        msg << name << ": " << r.best.differentPixels << " pixels (" << r.best.differentPercent
            << " %) differ by more than " << tolerance.channelThreshold
            << " (max channel difference " << r.best.maxChannelDifference << ") from "
            << r.bestBaseline.string() << "; allowed " << tolerance.maxDifferentPercent << " %";
    }
    r.passed = r.best.within(tolerance);
    if (!r.passed) {
        const auto testPath = outputDir / (name + ".test.png");
        const auto diffPath = outputDir / (name + ".diff.png");
        writePng(testPath, image);
        if (!r.best.diff.empty()) writePng(diffPath, r.best.diff);
        msg << "; wrote " << testPath.string() << " and " << diffPath.string();
    }
    r.message = msg.str();
    return r;
}

}  // namespace rockslide
