#pragma once
// Atomic output: write to a temporary name in the same folder, then rename over the target,
// so a reader never sees a half-written file under the final name.
#include <filesystem>
#include <string>
#include <string_view>

namespace rockslide {

// Writes `bytes` to `path` atomically (temp file, fsync, rename). Throws IoError.
void writeFileAtomic(const std::filesystem::path& path, std::string_view bytes);

// For writers that need a path (GDAL, HDF5): write to tempPath(), then commit().
// If commit() is never called the temporary file is removed.
class AtomicPath {
public:
    explicit AtomicPath(std::filesystem::path target);
    ~AtomicPath();
    AtomicPath(const AtomicPath&) = delete;
    AtomicPath& operator=(const AtomicPath&) = delete;
    const std::filesystem::path& tempPath() const { return m_temp; }
    const std::filesystem::path& target() const { return m_target; }
    void commit();

private:
    std::filesystem::path m_target, m_temp;
    bool m_committed = false;
};

std::string readFile(const std::filesystem::path& path);  // throws IoError

}  // namespace rockslide
