#pragma once
// An animation of a run for talks: one PNG per snapshot (plan view, particles coloured by
// speed on a fixed scale, time label), and an MP4 when ffmpeg is on PATH (skipped otherwise).
#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "render/Figures.hpp"

namespace rockslide {

struct AnimationResult {
    std::vector<std::filesystem::path> frames;
    std::filesystem::path mp4;  // empty when no MP4 was made
    std::string note;           // why not, when not
};

// Writes <dir>/frame_0000.png ... (each with `provenance` as PNG text) and the MP4 to
// `mp4Path` (skipped, with a note, if the path is empty or ffmpeg is missing or fails).
// `progress(done, total)` is called after each frame.
AnimationResult writeAnimation(const std::filesystem::path& dir,
                               const std::filesystem::path& mp4Path, const Raster& dem,
                               const std::vector<ParticleFrame>& frames, double maxSpeed,
                               double framesPerSecond, const FigureOptions& opt,
                               const std::map<std::string, std::string>& provenance,
                               const std::function<void(std::size_t, std::size_t)>& progress = {});

// The full path of an executable found on PATH, or empty.
std::filesystem::path findOnPath(const std::string& program);

}  // namespace rockslide
