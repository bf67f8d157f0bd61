#pragma once
// Plain log lines to stderr: "[stage] message". Quiet (warnings only) when ROCKSLIDE_QUIET=1.
#include <string>

#include <fmt/format.h>

namespace rockslide::log {

void write(const std::string& level, const std::string& text);
bool verbose();

template <typename... Args>
void info(fmt::format_string<Args...> f, Args&&... args) {
    if (verbose()) write("info", fmt::format(f, std::forward<Args>(args)...));
}
template <typename... Args>
void warn(fmt::format_string<Args...> f, Args&&... args) {
    write("warn", fmt::format(f, std::forward<Args>(args)...));
}

}  // namespace rockslide::log
