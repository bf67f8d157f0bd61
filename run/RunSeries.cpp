#include "run/RunSeries.hpp"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <sstream>

#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"

namespace rockslide {

std::array<std::vector<double>*, 21> RunSeries::arrays() {
    return {&time,     &monitorVelocity, &monitorVelocityPaper, &broken,       &brokenByPart,
            &kinetic,  &potential,       &elastic,              &friction,     &damping,
            &maxSpeed, &meanSpeed,       &front,                &partP95,      &snapshotTime,
            &snapshotPosition, &snapshotVelocity, &entrained, &entrainmentWork, &entrainmentSupplied,
            &snapshotVolumeFactor};
}

std::array<const std::vector<double>*, 21> RunSeries::arrays() const {
    std::array<const std::vector<double>*, 21> out{};
    const auto all = const_cast<RunSeries*>(this)->arrays();
    std::copy(all.begin(), all.end(), out.begin());
    return out;
}

void RunSeries::save(const std::filesystem::path& file) const {
    std::ostringstream out(std::ios::binary);
    const auto pod = [&](const auto& v) { out.write(reinterpret_cast<const char*>(&v), sizeof v); };
    for (const std::vector<double>* v : arrays()) {
        pod(static_cast<std::uint64_t>(v->size()));
        out.write(reinterpret_cast<const char*>(v->data()), static_cast<std::streamsize>(v->size() * sizeof(double)));
    }
    pod(static_cast<std::uint64_t>(released.size()));
    for (bool r : released) pod(r);
    pod(peakKinetic);
    writeFileAtomic(file, out.str());
}

void RunSeries::load(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    const auto fail = [&](const char* what) {
        throw IoError(file.string(), std::string("run series checkpoint is ") + what, "delete the scratch folder");
    };
    if (!in) fail("unreadable");
    const auto pod = [&](auto& v) {
        if (!in.read(reinterpret_cast<char*>(&v), sizeof v)) fail("truncated");
    };
    for (std::vector<double>* v : arrays()) {
        std::uint64_t n = 0;
        pod(n);
        if (n > (1ull << 40) / sizeof(double)) fail("corrupt (absurd array size)");
        v->resize(n);
        if (!in.read(reinterpret_cast<char*>(v->data()), static_cast<std::streamsize>(n * sizeof(double))))
            fail("truncated");
    }
    std::uint64_t parts = 0;
    pod(parts);
    if (parts > 100000) fail("corrupt (absurd part count)");
    if (!released.empty() && parts != released.size())
        throw IoError(file.string(),
                      "run series checkpoint holds " + std::to_string(parts) + " source part(s), the run " +
                          std::to_string(released.size()),
                      "delete the scratch folder (the source changed since the checkpoint)");
    released.assign(parts, false);
    for (std::size_t k = 0; k < parts; ++k) {
        bool r = false;
        pod(r);
        released[k] = r;
    }
    pod(peakKinetic);
}

}  // namespace rockslide
