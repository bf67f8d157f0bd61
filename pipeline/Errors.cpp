#include "pipeline/Errors.hpp"

#include <fmt/format.h>

namespace rockslide {
namespace {
std::string withFix(std::string text, const std::string& fix) {
    if (!fix.empty()) text += " (" + fix + ")";
    return text;
}
}  // namespace

ConfigError::ConfigError(std::string file, std::string keyPath, const std::string& message,
                         const std::string& fix)
    : Error(withFix(fmt::format("{}: {}: {}", file.empty() ? "<config>" : file,
                                keyPath.empty() ? "<top level>" : keyPath, message),
                    fix)),
      m_file(std::move(file)),
      m_keyPath(std::move(keyPath)) {}

IoError::IoError(std::string file, const std::string& message, const std::string& fix)
    : Error(withFix(fmt::format("{}: {}", file, message), fix)), m_file(std::move(file)) {}

SimulationError::SimulationError(std::int64_t step, double time, std::int64_t particle,
                                 const std::string& message)
    : Error(particle >= 0
                ? fmt::format("simulation failed at step {}, t = {:.6g} s, particle {}: {}", step,
                              time, particle, message)
                : fmt::format("simulation failed at step {}, t = {:.6g} s: {}", step, time, message)),
      m_step(step),
      m_time(time),
      m_particle(particle) {}

}  // namespace rockslide
