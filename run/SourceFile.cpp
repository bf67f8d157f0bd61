#include "run/SourceFile.hpp"

#include <string>

#include "pipeline/Errors.hpp"
#include "pipeline/Hdf5File.hpp"

namespace rockslide {

SourceParticles readSourceFile(const std::filesystem::path& file) {
    constexpr const char* kFix = "rerun the source stage";
    if (!std::filesystem::exists(file)) throw IoError(file.string(), "does not exist", kFix);
    const Hdf5File h(file, Hdf5File::Mode::ReadOnly);
    for (const char* d : {"particles/position", "particles/radius", "particles/part", "particles/monitor", "bonds/pairs"})
        if (!h.exists(d)) throw IoError(file.string(), std::string("has no dataset ") + d, kFix);
    for (const char* a : {"origin_x", "origin_y", "epsg"})
        if (!h.hasAttribute("/", a)) throw IoError(file.string(), std::string("has no root attribute '") + a + "'", kFix);
    SourceParticles s;
    const auto flat = h.readDoubles("particles/position");
    s.radius = h.readDoubles("particles/radius");
    s.part = h.readInts("particles/part");
    s.monitor = h.readInts("particles/monitor");
    s.bondPairs = h.readInts("bonds/pairs");
    s.originX = h.numberAttribute("/", "origin_x");
    s.originY = h.numberAttribute("/", "origin_y");
    s.epsg = static_cast<int>(h.numberAttribute("/", "epsg"));
    if (h.hasAttribute("/", "porosity")) s.porosity = h.numberAttribute("/", "porosity");
    const std::size_t n = s.radius.size();
    if (flat.size() != 3 * n || s.part.size() != n || s.monitor.size() != n || s.bondPairs.size() % 2)
        throw IoError(file.string(), "particle arrays have inconsistent lengths", kFix);
    s.position.resize(n);
    for (std::size_t i = 0; i < n; ++i) s.position[i] = dem::Vec3(flat[3 * i], flat[3 * i + 1], flat[3 * i + 2]);
    return s;
}

}  // namespace rockslide
