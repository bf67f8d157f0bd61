#include "stages/SourceStage.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "dem/Errors.hpp"
#include "dem/source/SourcePacker.hpp"
#include "pipeline/AtomicFile.hpp"
#include "pipeline/Errors.hpp"
#include "pipeline/Hdf5File.hpp"
#include "pipeline/Log.hpp"
#include "pipeline/StageContext.hpp"
#include "run/SimulationFile.hpp"
#include "terrain/RasterIo.hpp"
#include "terrain/SiteData.hpp"
#include "terrain/SiteRelease.hpp"

namespace rockslide {

void SourceStage::declareOptions(OptionSet& o) const {
    o.add("particle_count", OptionType::Integer,
          "number of spheres in the source; too few to fill it (spheres wider than 0.72 of the source's median "
          "thickness before packing, or a packing porosity outside 0.25-0.65 after) is an error that names a count "
          "that fills it (reduced Wenjiagou: 875 and more pack, 1,400 suggested; tiny chute: 85 and more)")
        .defaultValue(12500).min(10);
    o.add("radius_ratio", OptionType::Number, "Rmax / Rmin, radii uniform between").unit("1").defaultValue(1.66).min(1.0);
    o.add("seed", OptionType::Integer, "random seed of the packing").defaultValue(20080512).min(0);
    o.add("bond_gap_ratio", OptionType::Number,
          "pairs with a surface gap <= this x min(Ri, Rj) are neighbours; bonded within a part")
        .unit("1").defaultValue(0.05).min(0.0).max(1.0);
    o.add("monitors", OptionType::NumberList,
          "monitoring particles per source part, one count per part (Wenjiagou: 15, 16, 25); null: the site's "
          "(site.json's release.parts[].monitors)")
        .nullable().defaultValue(nullptr).listSize(1, 1000).min(0.0);
    o.add("overlap_tolerance", OptionType::Number, "mean overlap / radius accepted after each growth step")
        .unit("1").defaultValue(5e-2).min(1e-4).max(0.2);
}

void SourceStage::validate(const Options& o, Validator& v) const {
    if (o.isNull("monitors")) return;  // the site's: checked once the parts are known
    double wanted = 0;
    for (double m : o.numbers("monitors")) wanted += m;
    if (static_cast<double>(o.integer("particle_count")) < wanted)
        v.fail("particle_count",
               fmt::format("{} particles cannot hold the {:g} monitoring particles of source.monitors",
                           o.integer("particle_count"), wanted),
               fmt::format("raise particle_count to well above {:g}, or lower monitors", wanted));
}

namespace {

// The packer seeds centres in proportion to the source thickness, so part p receives a
// binomial share of the particles (mean n s, variance n s (1 - s), s its share of the summed
// thickness). Its monitors must fit three standard deviations below the mean, or the packing
// fails on the split by chance. Returns the smallest count that meets that for every part
// (the given count when it does).
long particlesForMonitors(long count, const std::vector<double>& share, const std::vector<double>& monitors) {
    auto fits = [&](long n) {
        for (std::size_t p = 0; p < share.size(); ++p) {
            if (monitors[p] <= 0) continue;
            const double mean = n * share[p], sd = std::sqrt(n * share[p] * (1 - share[p]));
            if (mean - 3 * sd < monitors[p]) return false;
        }
        return true;
    };
    long n = count;
    while (!fits(n) && n < 100000000) n = std::max(n + 1, n + n / 8);
    return n;
}

dem::PackingOptions packingOptions(const Options& opt, const std::vector<double>& monitors, int threads) {
    dem::PackingOptions po;
    po.count = static_cast<int>(opt.integer("particle_count"));
    po.radiusRatio = opt.number("radius_ratio");
    po.seed = static_cast<std::uint64_t>(opt.integer("seed"));
    po.bondGapRatio = opt.number("bond_gap_ratio");
    for (double m : monitors) po.monitors.push_back(static_cast<int>(m));
    po.overlapTolerance = opt.number("overlap_tolerance");
    po.threads = threads;
    return po;
}

}  // namespace

void SourceStage::run(StageContext& ctx) const {
    const Options& opt = ctx.options();
    const auto siteDir = ctx.inputDir("terrain.site");
    const auto ingestDir = ctx.inputDir("terrain.ingest");
    const Raster dem = readRaster(ingestDir / "dem.tif");
    checkSiteOnDem(siteDir, dem, ingestDir / "dem.tif");
    const Raster thick = readRaster(siteDir / "source_thickness.tif");
    const Raster parts = readRaster(siteDir / "source_parts.tif");
    // The local frame's origin: the DEM's south-west corner (CONTRACTS.md).
    const double originX = dem.minX(), originY = dem.minY();

    // The source grid: the site rasters' cells with a part, cropped with a margin,
    // slip-surface elevation sampled from the DEM.
    int c0 = thick.cols(), c1 = -1, r0 = thick.rows(), r1 = -1;
    for (int r = 0; r < parts.rows(); ++r)
        for (int c = 0; c < parts.cols(); ++c) {
            const double p = parts.at(c, r), t = thick.at(c, r);
            if (std::isfinite(p) && p > 0 && std::isfinite(t) && t > 0) {
                c0 = std::min(c0, c);
                c1 = std::max(c1, c);
                r0 = std::min(r0, r);
                r1 = std::max(r1, r);
            }
        }
    if (c1 < 0)
        throw IoError((siteDir / "source_parts.tif").string(), "no cell has a part id and a thickness > 0",
                      "check terrain.site's source outputs");
    // Three cells of margin: the slip-surface normal is a central difference one cell wide,
    // and the grid clamps at its border (a one-cell margin tilted the normal at the outline).
    const int margin = 3;
    c0 = std::max(0, c0 - margin);
    r0 = std::max(0, r0 - margin);
    c1 = std::min(parts.cols() - 1, c1 + margin);
    r1 = std::min(parts.rows() - 1, r1 + margin);
    dem::SourceGrid grid;
    grid.cols = c1 - c0 + 1;
    grid.rows = r1 - r0 + 1;
    grid.cellSize = parts.cellSize();
    grid.originX = parts.originX() + c0 * parts.cellSize() - originX;
    grid.originY = parts.originY() - r0 * parts.cellSize() - originY;
    for (int r = r0; r <= r1; ++r)
        for (int c = c0; c <= c1; ++c) {
            const double x = parts.cellCenterX(c), y = parts.cellCenterY(r);
            const double z = dem.sample(x, y);
            if (!std::isfinite(z))
                throw IoError((ingestDir / "dem.tif").string(), "no elevation under the source at x = " +
                                                                    std::to_string(x) + ", y = " + std::to_string(y));
            grid.bottom.push_back(z);
            const double t = thick.at(c, r), p = parts.at(c, r);
            const bool in = std::isfinite(t) && t > 0 && std::isfinite(p) && p > 0;
            grid.thickness.push_back(in ? t : 0.0);
            grid.part.push_back(in ? static_cast<std::int32_t>(std::lround(p)) : 0);
        }

    // The parts 1..N (no gaps), their names and monitors: source.monitors, else the site's.
    try {
        grid.check();
    } catch (const dem::ParameterError& e) {
        throw IoError((siteDir / "source_parts.tif").string(), e.message(), e.fix());
    }
    const int partCount = grid.partCount();
    const auto siteFile = siteDir / "site.json";
    const std::vector<SiteReleasePart> release =
        std::filesystem::exists(siteFile) ? siteReleaseFromJson(readJsonFile(siteFile), siteFile.string())
                                          : std::vector<SiteReleasePart>{};
    if (!release.empty() && static_cast<int>(release.size()) != partCount)
        throw IoError(siteFile.string(),
                      fmt::format("release.parts lists {} part(s), source_parts.tif holds {}", release.size(), partCount),
                      "rerun terrain.site");
    std::vector<double> monitors;
    if (!opt.isNull("monitors")) {
        monitors = opt.numbers("monitors");
        if (static_cast<int>(monitors.size()) != partCount)
            throw ConfigError("", "source.monitors",
                              fmt::format("{} monitor counts for a source of {} part(s) (terrain.site's source_parts.tif)",
                                          monitors.size(), partCount),
                              fmt::format("give one count per part ({} numbers), or null for the site's", partCount));
    } else {
        for (const auto& r : release) {
            if (r.monitors < 0)
                throw IoError(siteFile.string(), fmt::format("release.parts' part {} has no monitors", r.id),
                              "set source.monitors, one count per part");
            monitors.push_back(r.monitors);
        }
        if (release.empty()) monitors.assign(static_cast<std::size_t>(partCount), 0.0);
    }
    {
        std::vector<double> share(static_cast<std::size_t>(partCount), 0.0);
        double total = 0;
        for (std::size_t k = 0; k < grid.part.size(); ++k)
            if (grid.part[k] >= 1 && grid.part[k] <= partCount && grid.thickness[k] > 0) {
                share[static_cast<std::size_t>(grid.part[k]) - 1] += grid.thickness[k];
                total += grid.thickness[k];
            }
        for (double& s : share) s /= total;
        const long count = opt.integer("particle_count");
        double wanted = 0;
        for (double m : monitors) wanted += m;
        if (static_cast<double>(count) < wanted)
            throw Error(fmt::format("source.particle_count = {}: cannot hold the {:g} monitoring particles of the "
                                    "parts (raise source.particle_count to well above {:g}, or lower source.monitors)",
                                    count, wanted, wanted));
        long needed = particlesForMonitors(count, share, monitors);
        // The count asked for must also fill the source (SourcePacker::fillCheck).
        for (int pass = 0; pass < 4 && needed > count; ++pass) {
            dem::PackingOptions probe = packingOptions(opt, monitors, ctx.threads());
            probe.count = static_cast<int>(needed);
            const long fill = dem::SourcePacker(probe).fillCheck(grid).suggestedCount;
            if (fill <= needed) break;
            needed = particlesForMonitors(fill, share, monitors);
        }
        if (needed > count) {
            std::string shares;
            for (int p = 1; p <= partCount; ++p)
                shares += fmt::format("{}{} {:.0f} %", p > 1 ? ", " : "", sitePartName(release, p),
                                      100 * share[static_cast<std::size_t>(p) - 1]);
            throw Error(fmt::format(
                "source.particle_count = {}: too few for the monitors of source.monitors: the parts hold {} of the "
                "source, so a part would get fewer particles than its monitors (raise source.particle_count to at "
                "least {}, or lower source.monitors)",
                count, shares, needed));
        }
    }

    ctx.progress().begin("packing", 1.0, "packs");
    dem::SourcePacking pack;
    try {
        pack = dem::SourcePacker(packingOptions(opt, monitors, ctx.threads())).pack(grid);
    } catch (const dem::ParameterError& e) {
        if (e.field() != "particle_count") throw;
        throw Error(fmt::format("source.particle_count = {}: {} ({})", opt.integer("particle_count"), e.message(),
                                e.fix()));
    }
    ctx.progress().end();

    const std::size_t n = pack.position.size();
    {
        Hdf5File h5(ctx.output("source.h5"), Hdf5File::Mode::Create);
        std::vector<double> pos(3 * n);
        for (std::size_t i = 0; i < n; ++i)
            for (int d = 0; d < 3; ++d) pos[3 * i + d] = pack.position[i][d];
        h5.write("particles/position", pos, "m", "packed particle centres (x, y, z), local frame", {n, 3});
        h5.write("particles/radius", pack.radius, "m", "particle radii");
        h5.write("particles/part", pack.part, "1",
                 "source part of each particle, 1..P (site.json's release.parts; Wenjiagou 1 = I, 2 = II, 3 = III)");
        h5.write("particles/monitor", pack.monitor, "1",
                 "0, or the monitoring point's number within its part (1-based)");
        std::vector<std::int32_t> pairs;
        for (const auto& [a, b] : pack.bonds) {
            pairs.push_back(a);
            pairs.push_back(b);
        }
        h5.write("bonds/pairs", pairs, "1", "the two particle indices (0-based) of each parallel bond",
                 {pack.bonds.size(), 2});
        h5.setAttribute("/", "origin_x", originX);
        h5.setAttribute("/", "origin_y", originY);
        h5.setAttribute("/", "epsg", static_cast<std::int64_t>(dem.epsg()));
        h5.setAttribute("/", "porosity", pack.porosity);
        h5.setAttribute("/", "coordination_number", pack.coordinationNumber);
        h5.setAttribute("/", "bulk_volume_m3", pack.bulkVolume);
        h5.setAttribute("/", "solid_volume_m3", pack.solidVolume);
        h5.stampProvenance(ctx.provenance());
    }
    const auto [rMin, rMax] = std::minmax_element(pack.radius.begin(), pack.radius.end());
    nlohmann::json j = {
        {"particles", n},
        {"bonds", pack.bonds.size()},
        {"porosity", pack.porosity},
        {"coordination_number", pack.coordinationNumber},
        {"bond_coordination_number", pack.bondCoordination},
        {"cross_scarp_neighbours_unbonded", pack.crossPartNeighbours},
        {"bulk_volume_m3", pack.bulkVolume},
        {"solid_volume_m3", pack.solidVolume},
        {"radius_min_m", *rMin},
        {"radius_max_m", *rMax},
        {"particles_per_part", pack.partCount},
        {"growth_steps", pack.growthSteps},
        {"relaxation_sweeps", pack.sweeps},
        {"origin_x", originX},
        {"origin_y", originY},
        {"provenance", ctx.provenance().toJson()},
    };
    writeFileAtomic(ctx.output("source.json"), j.dump(2));
    ctx.summary()["particles"] = n;
    ctx.summary()["bonds"] = pack.bonds.size();
    ctx.summary()["porosity"] = pack.porosity;
    ctx.summary()["coordination_number"] = pack.coordinationNumber;
    ctx.summary()["solid_volume_m3"] = pack.solidVolume;
    log::info("source: {} particles, {} bonds, porosity {:.3f}, coordination {:.2f}, solid {:.3g} m3", n,
              pack.bonds.size(), pack.porosity, pack.coordinationNumber, pack.solidVolume);
}

}  // namespace rockslide
