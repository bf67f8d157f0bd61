#include "analysis/DepositAnalysis.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "pipeline/Errors.hpp"
#include "run/RunMetrics.hpp"

namespace rockslide {

namespace {

bool sameGrid(const Raster& a, const Raster& b) {
    return a.cols() == b.cols() && a.rows() == b.rows() &&
           std::abs(a.originX() - b.originX()) <= 1e-6 * a.cellSize() &&
           std::abs(a.originY() - b.originY()) <= 1e-6 * a.cellSize() &&
           std::abs(a.cellSize() - b.cellSize()) <= 1e-9 * a.cellSize();
}

nlohmann::json num(double v) {
    return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

AnalysisProducts analyseDeposit(const AnalysisInputs& in, const AnalysisOptions& o) {
    const std::size_t N = in.radii.size();
    const std::size_t S = in.snapshotTime.size();
    if (N == 0) throw Error("simulation.h5: /particles/radius is empty");
    if (S == 0)
        throw Error(
            "simulation.h5: /snapshots/time is empty (no snapshot to take the deposit from)");
    if (in.snapshotPosition.size() != S * N * 3)
        throw Error(
            fmt::format("simulation.h5: /snapshots/position has {} values, expected S x N x 3 = {}",
                        in.snapshotPosition.size(), S * N * 3));
    if (in.snapshotVelocity.size() != S * N * 3)
        throw Error(
            fmt::format("simulation.h5: /snapshots/velocity has {} values, expected S x N x 3 = {}",
                        in.snapshotVelocity.size(), S * N * 3));
    const bool grown = !in.snapshotVolumeFactor.empty();
    if (grown && in.snapshotVolumeFactor.size() != S * N)
        throw Error(fmt::format("simulation.h5: /snapshots/volume_factor has {} values, expected S x N = {}",
                                in.snapshotVolumeFactor.size(), S * N));
    const bool hasSource = in.sourceThickness.cols() > 0;
    if (hasSource && !sameGrid(in.dem, in.sourceThickness))
        throw Error("source_thickness.tif is not on the grid of dem.tif");

    AnalysisProducts p;
    const DepositRasterizer rasterizer(in.dem, in.originX, in.originY, in.porosity);
    p.maxThickness = in.dem.likeThis(0.0);
    p.maxVelocity = in.dem.likeThis(0.0);
    p.particleSpeed.resize(S * N);
    std::vector<double> pos(N * 3), vel(N * 3), factor(grown ? N : 0);
    for (std::size_t s = 0; s < S; ++s) {
        std::copy_n(in.snapshotPosition.begin() + static_cast<std::ptrdiff_t>(s * N * 3), N * 3,
                    pos.begin());
        std::copy_n(in.snapshotVelocity.begin() + static_cast<std::ptrdiff_t>(s * N * 3), N * 3,
                    vel.begin());
        if (grown)
            std::copy_n(in.snapshotVolumeFactor.begin() + static_cast<std::ptrdiff_t>(s * N), N, factor.begin());
        DepositBudget budget;
        Raster thick = rasterizer.thickness(pos, in.radii, &budget, factor);
        Raster speed = rasterizer.meanSpeed(pos, in.radii, vel, factor);
        for (std::size_t k = 0; k < thick.data().size(); ++k) {
            p.maxThickness.data()[k] = std::max(p.maxThickness.data()[k], thick.data()[k]);
            p.maxVelocity.data()[k] = std::max(p.maxVelocity.data()[k], speed.data()[k]);
        }
        for (std::size_t i = 0; i < N; ++i)
            p.particleSpeed[s * N + i] =
                std::sqrt(vel[3 * i] * vel[3 * i] + vel[3 * i + 1] * vel[3 * i + 1] +
                          vel[3 * i + 2] * vel[3 * i + 2]);
        p.speedFields.push_back(std::move(speed));
        if (s + 1 == S) {
            p.depositThickness = std::move(thick);
            p.budget = budget;
        }
    }

    p.preEventSurface = in.dem.likeThis(0.0);
    p.postEventDem = in.dem.likeThis(0.0);
    for (std::size_t k = 0; k < in.dem.data().size(); ++k) {
        const double z = in.dem.data()[k];
        p.preEventSurface.data()[k] = z + (hasSource ? in.sourceThickness.data()[k] : 0.0);
        p.postEventDem.data()[k] = z + p.depositThickness.data()[k];
    }
    p.outline = traceOutline(p.depositThickness, o.outlineThickness);

    // Crown: site.json's, else the highest point of the pre-event surface over the source.
    double cx = in.crownX, cy = in.crownY, cz = in.crownZ;
    p.crownFromSite = in.hasCrown;
    if (!in.hasCrown) {
        if (!hasSource)
            throw Error(
                "no crown: site.json has no \"crown\" and there is no source_thickness.tif to find "
                "it from");
        double best = -std::numeric_limits<double>::infinity();
        for (int r = 0; r < in.dem.rows(); ++r)
            for (int c = 0; c < in.dem.cols(); ++c)
                if (in.sourceThickness.at(c, r) > 0 && p.preEventSurface.at(c, r) > best) {
                    best = p.preEventSurface.at(c, r);
                    cx = in.dem.cellCenterX(c);
                    cy = in.dem.cellCenterY(r);
                    cz = best;
                }
        if (!std::isfinite(best)) throw Error("no crown: source_thickness.tif is zero everywhere");
    }
    p.runout = computeRunout(p.depositThickness, in.dem, cx, cy, cz, in.path, o.runout);
    p.motion = computeMotion(in.series, o.durationSpeed);
    const double spacing = o.profileSpacing > 0 ? o.profileSpacing : 0.5 * in.dem.cellSize();
    for (const auto& line : in.profiles)
        p.profiles.push_back(sampleProfile(line, p.preEventSurface, p.postEventDem, spacing));
    return p;
}

nlohmann::json AnalysisProducts::metrics(const AnalysisOptions& o) const {
    nlohmann::json m = runout.toJson();
    const double cellArea = depositThickness.cellSize() * depositThickness.cellSize();
    double sourceBulk = 0;
    for (std::size_t k = 0; k < preEventSurface.data().size(); ++k)
        sourceBulk +=
            (preEventSurface.data()[k] - (postEventDem.data()[k] - depositThickness.data()[k])) *
            cellArea;
    m["crown_from"] = crownFromSite ? "site.json crown" : "highest source cell";
    m["deposit_solid_volume_m3"] = budget.solidVolumeOnGrid;
    m["particles_solid_volume_m3"] = budget.solidVolumeTotal;
    m["particles_off_grid"] = budget.particlesOffGrid;
    m["source_bulk_volume_m3"] = sourceBulk;
    m["peak_speed_m_s"] = motion.peakSpeed;
    m["peak_speed_time_s"] = motion.peakSpeedTime;
    m["duration_s"] = num(motion.duration);
    m["motion"] = motion.toJson();
    m["options"] = {{"toe_thickness_m", o.runout.toeThickness},
                    {"min_patch_volume_fraction", o.runout.minPatchVolumeFraction},
                    {"area_thickness_m", o.runout.areaThickness},
                    {"outline_thickness_m", o.outlineThickness},
                    {"duration_speed_m_s", o.durationSpeed},
                    {"stop_speed_m_s", num(motion.stopSpeed)}};
    m["definitions"] = {
        {"deposit_thickness",
         "bulk thickness: the final particles' sphere volumes spread over the cells under their "
         "footprint "
         "(weight = vertical chord) and divided by (1 - porosity of the source packing) and the "
         "cell area"},
        {"toe",
         "the deposit cell (thickness >= toe_thickness_m, in an 8-connected patch holding >= "
         "min_patch_volume_fraction of the deposit volume) farthest horizontally from the crown"},
        {"runout_m", "horizontal distance from the crown to the toe"},
        {"fall_height_m",
         "crown elevation minus the ground (sliding-surface DEM) elevation at the toe"},
        {"h_over_l", "fall_height_m / runout_m"},
        {"fahrboeschung_deg", "atan(H / L) in degrees"},
        {"path_runout_m",
         "travel along site.json's path: the largest arc-length projection of a deposit cell kept "
         "for the toe "
         "(the path toe) minus the crown's; compare with the paper's run-out on our "
         "reconstruction, whose path "
         "is the field run-out long"},
        {"path_fall_height_m", "crown elevation minus the ground elevation at the path toe"},
        {"runout_mass_quantiles_m",
         "horizontal distance from the crown within which the given fraction of the deposit volume "
         "lies"},
        {"deposit_area_m2", "cells with thickness >= area_thickness_m times the cell area"},
        {"deposit_volume_m3", "sum of bulk thickness times cell area"},
        {"duration_s", "time after which the mean particle speed stays below duration_speed_m_s"},
        {"part_stop_time_s", "motion.parts.*.stop_time_s (of /series/part_speed_p95, with simulate's stop_speed_m_s): " +
                                 partStopTimeDefinition() + " (null: still moving at the end, or never moved)"},
        {"peak_speed_m_s", "maximum of /series/max_speed"}};
    return m;
}

}  // namespace rockslide
