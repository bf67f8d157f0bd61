#include "dem/bench/AvalancheScenario.hpp"

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "dem/Errors.hpp"
#include "dem/bench/BenchDataDir.hpp"

namespace rockslide::dem::bench {

WallMesh readAsciiStl(const std::filesystem::path& path, std::int32_t surfaceId) {
    std::ifstream in(path);
    if (!in) throw FileError(path.string(), "cannot open STL file", "check the path");
    WallMesh mesh;
    std::map<std::array<double, 3>, std::int32_t> index;
    std::string word;
    std::array<std::int32_t, 3> tri{};
    int corner = 0;
    while (in >> word) {
        if (word != "vertex") continue;
        std::array<double, 3> p{};
        if (!(in >> p[0] >> p[1] >> p[2])) throw FileError(path.string(), "bad vertex line", "");
        for (double& c : p)
            if (c == 0.0) c = 0.0;  // -0 and 0 are the same vertex
        auto [it, inserted] = index.try_emplace(p, static_cast<std::int32_t>(mesh.vertices.size()));
        if (inserted) mesh.vertices.emplace_back(p[0], p[1], p[2]);
        tri[corner++] = it->second;
        if (corner == 3) {
            mesh.triangles.push_back(tri);
            mesh.surfaceIds.push_back(surfaceId);
            corner = 0;
        }
    }
    if (mesh.triangles.empty()) throw FileError(path.string(), "no triangles in STL", "give an ASCII STL");
    return mesh;
}

std::filesystem::path defaultAvalancheData() {
    if (const char* env = std::getenv("ROCKSLIDE_BENCH_DATA")) return env;
    // The peer scenario's files (docs/bench-scenario.md; made by gen_particles.py).
    return ROCKSLIDE_BENCH_DATA_DIR;
}

std::unique_ptr<Simulation> makeAvalanche(const std::filesystem::path& dataDir, int threads, double skin) {
    SimulationSettings settings;
    settings.gravity = Vec3(0.0, 0.0, -9.81);
    settings.timestep = 7.0157e-4;
    settings.threads = threads;
    settings.skin = skin;
    settings.guardInterval = 1000;
    settings.maxSpeed = 200.0;  // sqrt(2 g H) for H ~ 600 m is 108 m/s
    auto sim = std::make_unique<Simulation>(settings);
    ContactLaw pp = ContactLaw::linear(2e11, 2e11, 0.35);
    pp.damping = DampingModel::MassProportional;
    pp.dampingRate = 202.457;
    ContactLaw pw = pp;
    pw.friction = 0.2;
    sim->setContactLaw(0, 0, pp);
    sim->setContactLaw(0, 1, pw);
    sim->setWallMesh(readAsciiStl(dataDir / "slope.stl", 0));
    sim->setSurfaceMaterial(0, 1);
    sim->addPlane(Vec3(0, 0, 0), Vec3(0, 0, 1), 1);      // run-out
    sim->addPlane(Vec3(0, 0, 0), Vec3(0, 1, 0), 1);      // side wall y = 0
    // The other side wall: y = 408 m, or the width a scaled scenario's channel.txt gives
    // (bench/data/gen_particles.py --nx --ny).
    double width = 408.0;
    if (std::ifstream ch(dataDir / "channel.txt"); ch) {
        std::string key;
        if (!(ch >> key >> width) || key != "width_m" || !(width > 0.0))
            throw FileError((dataDir / "channel.txt").string(), "is not 'width_m W' with W > 0",
                            "regenerate it with bench/data/gen_particles.py");
    }
    sim->addPlane(Vec3(0, width, 0), Vec3(0, -1, 0), 1);  // side wall y = width
    const auto file = dataDir / "particles.txt";
    std::ifstream in(file);
    if (!in)
        throw FileError(file.string(), "cannot open particle file",
                      "set --data or ROCKSLIDE_BENCH_DATA to a folder with the scenario's "
                      "particles.txt and slope.stl (bench/data/; docs/bench-scenario.md)");
    sim->reserve(12500);
    double x, y, z, r;
    while (in >> x >> y >> z >> r) sim->addParticle(Vec3(x, y, z), r, 2720.0, 0, 0);
    if (sim->size() == 0) throw FileError(file.string(), "no particles read", "");
    return sim;
}

AvalancheResult runAvalanche(const std::filesystem::path& dataDir, int threads, std::int64_t steps, double skin,
                             const std::filesystem::path& resumeFrom, const std::filesystem::path& saveTo) {
    auto sim = makeAvalanche(dataDir, threads, skin);
    if (!resumeFrom.empty()) sim->loadCheckpoint(resumeFrom);
    AvalancheResult res;
    res.threads = sim->threads();
    res.particles = sim->size();
    const auto t0 = std::chrono::steady_clock::now();
    res.steps = sim->run(steps);
    const auto t1 = std::chrono::steady_clock::now();
    res.loopSeconds = std::chrono::duration<double>(t1 - t0).count();
    if (!saveTo.empty()) sim->saveCheckpoint(saveTo);
    res.particleStepsPerSecond = static_cast<double>(res.particles) * static_cast<double>(res.steps) / res.loopSeconds;
    double mv = 0.0, m = 0.0;
    for (std::size_t i = 0; i < sim->size(); ++i) {
        mv += sim->masses()[i] * sim->velocities()[i].x();
        m += sim->masses()[i];
    }
    res.meanDownslopeVelocity = mv / m;
    res.coordinationNumber = sim->coordinationNumber();
    std::uint64_t h = 1469598103934665603ull;
    for (auto span : {sim->positions(), sim->velocities(), sim->angularVelocities()}) {
        const auto* bytes = reinterpret_cast<const unsigned char*>(span.data());
        for (std::size_t b = 0; b < span.size() * sizeof(Vec3); ++b) h = (h ^ bytes[b]) * 1099511628211ull;
    }
    res.stateHash = h;
    res.bytesPerParticle = sim->bytesPerParticle();
    res.rebuilds = sim->neighbourRebuilds();
    res.pairsPerParticle = sim->listStats().pairsPerParticle;
    res.wallCandidatesPerParticle = sim->listStats().wallCandidatesPerParticle;
    res.wallContactsPerParticle = static_cast<double>(sim->wallContactCount()) / static_cast<double>(sim->size());
    return res;
}

}  // namespace rockslide::dem::bench
