#pragma once
// Temp-name-then-rename for writers that need a path (GDAL). Local to terrain until every
// build has pipeline/AtomicFile.cpp; same semantics as rockslide::AtomicPath: the temporary
// lives in the target's folder (so rename is atomic) and is removed unless commit() is called.
#include <filesystem>
#include <string>

namespace rockslide {

class AtomicOutput {
public:
    explicit AtomicOutput(std::filesystem::path target);
    ~AtomicOutput();
    AtomicOutput(const AtomicOutput&) = delete;
    AtomicOutput& operator=(const AtomicOutput&) = delete;
    const std::filesystem::path& tempPath() const { return m_temp; }
    const std::filesystem::path& target() const { return m_target; }
    void commit();  // throws IoError

private:
    std::filesystem::path m_target, m_temp;
    bool m_committed = false;
};

// Writes text to `path` atomically (temp file in the same folder, then rename). Throws IoError.
void writeTextAtomic(const std::filesystem::path& path, const std::string& text);

}  // namespace rockslide
