#include "pipeline/AtomicFile.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "pipeline/Errors.hpp"

namespace rockslide {
namespace fs = std::filesystem;

namespace {
// A temporary name in the target's folder (rename is atomic only within one file system).
fs::path tempNameFor(const fs::path& target) {
    static std::atomic<unsigned> counter{0};
    return target.parent_path() /
           ("." + target.filename().string() + ".tmp-" + std::to_string(::getpid()) + "-" +
            std::to_string(counter++));
}
}  // namespace

void writeFileAtomic(const fs::path& path, std::string_view bytes) {
    if (!path.parent_path().empty()) fs::create_directories(path.parent_path());
    const fs::path tmp = tempNameFor(path);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
        throw IoError(path.string(), std::string("cannot create: ") + std::strerror(errno),
                      "check that the folder is writable");
    std::size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0) {
            const int err = errno;
            ::close(fd);
            fs::remove(tmp);
            throw IoError(path.string(), std::string("write failed: ") + std::strerror(err),
                          "check free disk space");
        }
        done += static_cast<std::size_t>(n);
    }
    ::fsync(fd);
    ::close(fd);
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) {
        fs::remove(tmp);
        throw IoError(path.string(), "cannot rename into place: " + ec.message());
    }
}

AtomicPath::AtomicPath(fs::path target) : m_target(std::move(target)) {
    if (!m_target.parent_path().empty()) fs::create_directories(m_target.parent_path());
    m_temp = tempNameFor(m_target);
    // Keep the extension: some writers (GDAL drivers, PNG) pick behaviour from it.
    m_temp += m_target.extension();
}

AtomicPath::~AtomicPath() {
    if (!m_committed) {
        std::error_code ec;
        fs::remove(m_temp, ec);
    }
}

void AtomicPath::commit() {
    std::error_code ec;
    fs::rename(m_temp, m_target, ec);
    if (ec) throw IoError(m_target.string(), "cannot rename into place: " + ec.message());
    m_committed = true;
}

std::string readFile(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path.string(), "cannot open for reading", "check the path");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

}  // namespace rockslide
