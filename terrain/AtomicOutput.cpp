#include "terrain/AtomicOutput.hpp"

#include <unistd.h>

#include <atomic>
#include <fstream>
#include <system_error>

#include "pipeline/Errors.hpp"

namespace rockslide {
namespace {
std::atomic<int> g_counter{0};
}

AtomicOutput::AtomicOutput(std::filesystem::path target) : m_target(std::move(target)) {
    // Keep the extension last: GDAL and HDF5 tools guess formats from it.
    std::string stem = m_target.stem().string();
    std::string ext = m_target.extension().string();
    m_temp = m_target.parent_path() /
             (".tmp-" + stem + "-" + std::to_string(::getpid()) + "-" + std::to_string(g_counter++) + ext);
    std::error_code ec;
    if (!m_target.parent_path().empty()) std::filesystem::create_directories(m_target.parent_path(), ec);
}

AtomicOutput::~AtomicOutput() {
    if (!m_committed) {
        std::error_code ec;
        std::filesystem::remove(m_temp, ec);
    }
}

void AtomicOutput::commit() {
    std::error_code ec;
    std::filesystem::rename(m_temp, m_target, ec);
    if (ec)
        throw IoError(m_target.string(), "cannot move the finished file into place: " + ec.message(),
                      "check that the folder is writable");
    m_committed = true;
}

void writeTextAtomic(const std::filesystem::path& path, const std::string& text) {
    AtomicOutput out(path);
    {
        std::ofstream f(out.tempPath(), std::ios::binary);
        f << text;
        f.flush();
        if (!f) throw IoError(path.string(), "cannot write the file", "check that the folder is writable and the disk not full");
    }
    out.commit();
}

}  // namespace rockslide
