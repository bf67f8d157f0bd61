// Checkpoints: the complete dynamic state in one binary file, written atomically (temp file,
// fsync, rename), so a run killed at any moment resumes from the last complete file and
// continues bit-identically (the neighbour lists and histories are saved as they are, so the
// next rebuild happens at the same step and every sum runs in the same order).
#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "dem/detail/SimulationImpl.hpp"
#include "dem/BinaryReader.hpp"
#include "dem/BinaryWriter.hpp"
#include "dem/Errors.hpp"

namespace rockslide::dem {
namespace {

constexpr char kMagic[8] = {'R', 'S', 'D', 'E', 'M', 'C', 'K', '3'};

// FNV-1a over the payload: a torn or edited file is refused rather than resumed.
std::uint64_t fnv1a(const std::string& s) {
    std::uint64_t h = 1469598103934665603ull;
    for (unsigned char c : s) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

}  // namespace

void Simulation::saveCheckpoint(const std::filesystem::path& path) const {
    const Impl& s = *m_impl;
    std::ostringstream out;
    BinaryWriter w(out);
    w.pod(static_cast<std::uint64_t>(size()));
    w.pod(static_cast<std::uint64_t>(m_mesh.triangles.size()));
    w.pod(static_cast<std::uint64_t>(s.planes.size()));
    w.pod(static_cast<std::uint64_t>(m_modules.size()));
    w.pod(m_time);
    w.pod(m_step);
    w.pod(m_rebuilds);
    w.vec(m_x); w.vec(m_v); w.vec(m_w); w.vec(m_f); w.vec(m_t);
    w.vec(m_r); w.vec(m_m); w.vec(m_invM); w.vec(m_inertia); w.vec(m_invI);
    w.vec(m_material); w.vec(m_group); w.vec(m_flags);
    w.pod(static_cast<std::uint8_t>(s.listsValid));
    w.pod(static_cast<std::uint8_t>(s.forcesValid));
    w.pod(s.skin);
    w.pod(s.dt);
    w.vec(s.order);  // the places of the lists and histories below
    w.vec(s.xRef); w.vec(s.pairStart); w.vec(s.pairJ); w.vec(s.pairLaw); w.vec(s.pairShear);
    w.vec(s.pairTouch);
    w.vec(s.wallStart); w.vec(s.wallTri);
    w.vec(s.slotNormal); w.vec(s.slotShear); w.vec(s.slotEnergy); w.vec(s.slotCount);
    w.pod(s.dissFriction);
    w.pod(s.dissDamping);
    for (const auto& mod : m_modules) {
        w.str(mod->name());
        std::ostringstream ms;
        mod->save(ms);
        w.str(ms.str());
    }
    const std::string payload = out.str();
    const std::uint64_t hash = fnv1a(payload);

    const std::filesystem::path tmp = path.string() + ".tmp";
    {
        const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) throw FileError(tmp.string(), std::string("cannot create: ") + std::strerror(errno), "check the folder exists and is writable");
        auto writeAll = [&](const char* p, std::size_t n) {
            while (n > 0) {
                const ssize_t k = ::write(fd, p, n);
                if (k <= 0) {
                    ::close(fd);
                    throw FileError(tmp.string(), std::string("write failed: ") + std::strerror(errno), "check free disk space");
                }
                p += k;
                n -= static_cast<std::size_t>(k);
            }
        };
        writeAll(kMagic, sizeof kMagic);
        const std::uint64_t len = payload.size();
        writeAll(reinterpret_cast<const char*>(&len), sizeof len);
        writeAll(reinterpret_cast<const char*>(&hash), sizeof hash);
        writeAll(payload.data(), payload.size());
        if (::fsync(fd) != 0 || ::close(fd) != 0)
            throw FileError(tmp.string(), "fsync/close failed", "check the disk");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw FileError(path.string(), "cannot rename checkpoint into place: " + ec.message(), "");
}

void Simulation::loadCheckpoint(const std::filesystem::path& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw FileError(path.string(), "cannot open checkpoint", "check the path");
    std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (all.size() >= 8 && std::memcmp(all.data(), kMagic, 7) == 0 && all[7] != kMagic[7])
        throw FileError(path.string(), fmt::format("checkpoint format {} where this version reads {}", all[7], kMagic[7]),
                      "it was written by another version of rockslide: delete it and run from the start");
    if (all.size() < 24 || std::memcmp(all.data(), kMagic, 8) != 0)
        throw FileError(path.string(), "not a rockslide DEM checkpoint", "");
    std::uint64_t len = 0, hash = 0;
    std::memcpy(&len, all.data() + 8, 8);
    std::memcpy(&hash, all.data() + 16, 8);
    if (all.size() - 24 != len) throw FileError(path.string(), "checkpoint is truncated", "use an earlier checkpoint");
    std::string payload = all.substr(24);
    if (fnv1a(payload) != hash) throw FileError(path.string(), "checkpoint checksum mismatch (corrupt file)", "");
    std::istringstream in(std::move(payload));
    BinaryReader r(in, path.string(), "checkpoint", "use an earlier checkpoint");
    std::uint64_t n = 0, nTri = 0, nPlanes = 0, nMod = 0;
    r.pod(n); r.pod(nTri); r.pod(nPlanes); r.pod(nMod);
    Impl& s = *m_impl;
    if (nTri != m_mesh.triangles.size() || nPlanes != s.planes.size() || nMod != m_modules.size())
        throw FileError(path.string(),
                      "checkpoint does not match this simulation's walls or modules",
                      "set up the same walls and modules (same order) before loading");
    prepare();  // laws, walls and timestep of this set-up (particles are replaced below)
    r.pod(m_time); r.pod(m_step); r.pod(m_rebuilds);
    r.vec(m_x); r.vec(m_v); r.vec(m_w); r.vec(m_f); r.vec(m_t);
    r.vec(m_r); r.vec(m_m); r.vec(m_invM); r.vec(m_inertia); r.vec(m_invI);
    r.vec(m_material); r.vec(m_group); r.vec(m_flags);
    if (m_x.size() != n) throw FileError(path.string(), "checkpoint is corrupt (particle count)", "");
    std::uint8_t lv = 0, fv = 0;
    r.pod(lv); r.pod(fv);
    r.pod(s.skin);
    double dtSaved = 0.0;
    r.pod(dtSaved);
    r.vec(s.order);
    {
        std::vector<std::uint8_t> seen(n, 0);
        bool ok = s.order.size() == n;
        for (std::size_t p = 0; ok && p < n; ++p) {
            const std::int32_t i = s.order[p];
            ok = i >= 0 && static_cast<std::uint64_t>(i) < n && !seen[i];
            if (ok) seen[i] = 1;
        }
        if (!ok) throw FileError(path.string(), "checkpoint is corrupt (particle order)", "");
    }
    r.vec(s.xRef); r.vec(s.pairStart); r.vec(s.pairJ); r.vec(s.pairLaw); r.vec(s.pairShear);
    r.vec(s.pairTouch);
    r.vec(s.wallStart); r.vec(s.wallTri);
    s.wallAt.clear();  // valid until the next build, which queries every particle again
    r.vec(s.slotNormal); r.vec(s.slotShear); r.vec(s.slotEnergy); r.vec(s.slotCount);
    r.pod(s.dissFriction);
    r.pod(s.dissDamping);
    for (auto& mod : m_modules) {
        const std::string name = r.str();
        if (name != mod->name())
            throw FileError(path.string(), "checkpoint module '" + name + "' where this simulation has '" + mod->name() + "'",
                          "add the same modules in the same order before loading");
        std::istringstream ms(r.str());
        mod->load(ms);
    }
    s.prepared = false;
    prepare();  // laws and walls again, for the loaded particles
    // The run goes on with the timestep it was using: prepare() derives one from the current
    // state (modules' stiffness can change, e.g. bonds break), which would make a resumed run
    // differ from an uninterrupted one.
    const double dtCritical = criticalTimestep();
    if (!(dtSaved > 0.0) || dtSaved > dtCritical * (1.0 + 1e-12))
        throw FileError(path.string(), fmt::format("checkpoint timestep {:.6g} s is not usable here "
                                                 "(critical timestep {:.6g} s)", dtSaved, dtCritical),
                      "resume with the settings and modules of the run that wrote it");
    s.dt = dtSaved;
    s.gather(*this, threads());  // the engine's arrays, in the saved order
    s.deriveListData(*this, threads());
    s.listsValid = lv != 0;
    s.forcesValid = fv != 0;
}

}  // namespace rockslide::dem
