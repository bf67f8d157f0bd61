#include "render/Animation.hpp"

#include <sys/wait.h>
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "pipeline/Errors.hpp"
#include "render/PngFile.hpp"

namespace rockslide {

std::filesystem::path findOnPath(const std::string& program) {
    const char* path = std::getenv("PATH");
    if (!path) return {};
    std::stringstream ss(path);
    std::string dir;
    while (std::getline(ss, dir, ':')) {
        if (dir.empty()) continue;
        const auto p = std::filesystem::path(dir) / program;
        if (::access(p.c_str(), X_OK) == 0) return p;
    }
    return {};
}

namespace {

// Runs a program without a shell (no quoting issues with paths); returns its exit status.
int runProgram(const std::vector<std::string>& args) {
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const pid_t pid = ::fork();
    if (pid < 0) return -1;
    if (pid == 0) {
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    int status = 0;
    if (::waitpid(pid, &status, 0) < 0) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

AnimationResult writeAnimation(const std::filesystem::path& dir,
                               const std::filesystem::path& mp4Path, const Raster& dem,
                               const std::vector<ParticleFrame>& frames, double maxSpeed,
                               double framesPerSecond, const FigureOptions& opt,
                               const std::map<std::string, std::string>& provenance,
                               const std::function<void(std::size_t, std::size_t)>& progress) {
    if (frames.empty()) throw Error("animation: no snapshots to animate");
    if (!(framesPerSecond > 0)) throw Error("animation: frames per second must be > 0");
    AnimationResult r;
    std::filesystem::create_directories(dir);
    for (std::size_t i = 0; i < frames.size(); ++i) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04zu.png", i);
        FigureOptions o = opt;
        if (o.title.empty()) o.title = "Rock avalanche run";
        writePng(dir / name, renderAnimationFrame(dem, frames[i], maxSpeed, o), provenance);
        r.frames.push_back(dir / name);
        if (progress) progress(i + 1, frames.size());
    }
    if (mp4Path.empty()) {
        r.note = "no MP4 requested";
        return r;
    }
    const auto ffmpeg = findOnPath("ffmpeg");
    if (ffmpeg.empty()) {
        r.note = "ffmpeg is not on PATH: PNG frames only";
        return r;
    }
    // H.264 needs even sizes; yuv420p plays everywhere.
    const auto temp = mp4Path.parent_path() / ("." + mp4Path.filename().string() + ".tmp.mp4");
    const int rc = runProgram(
        {ffmpeg.string(), "-y", "-loglevel", "error", "-framerate", std::to_string(framesPerSecond),
         "-i", (dir / "frame_%04d.png").string(), "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v",
         "libx264", "-pix_fmt", "yuv420p", temp.string()});
    if (rc != 0 || !std::filesystem::exists(temp)) {
        std::error_code ec;
        std::filesystem::remove(temp, ec);
        r.note = "ffmpeg failed (exit " + std::to_string(rc) + "): PNG frames only";
        return r;
    }
    std::filesystem::rename(temp, mp4Path);
    r.mp4 = mp4Path;
    return r;
}

}  // namespace rockslide
