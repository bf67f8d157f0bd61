#include "pipeline/Log.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>

namespace rockslide::log {

bool verbose() {
    static const bool quiet = [] {
        const char* q = std::getenv("ROCKSLIDE_QUIET");
        return q && std::strcmp(q, "0") != 0;
    }();
    return !quiet;
}

void write(const std::string& level, const std::string& text) {
    static std::mutex mutex;
    std::lock_guard lock(mutex);
    if (level == "info")
        std::fprintf(stderr, "%s\n", text.c_str());
    else
        std::fprintf(stderr, "%s: %s\n", level.c_str(), text.c_str());
    std::fflush(stderr);
}

}  // namespace rockslide::log
