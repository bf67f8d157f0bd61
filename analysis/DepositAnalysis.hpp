#pragma once
// The analyse stage's computation on in-memory inputs (no file formats here, so it is tested on
// synthetic rasters and particles): deposit and post-event surface, outline, the r.avaflow-style
// maxima over all snapshots, metrics, profiles and the gridded speed at each snapshot.
#include <cstdint>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "analysis/DepositRasterizer.hpp"
#include "analysis/MotionMetrics.hpp"
#include "analysis/Polygons.hpp"
#include "analysis/Profiles.hpp"
#include "analysis/RunoutMetrics.hpp"
#include "terrain/Raster.hpp"

namespace rockslide {

struct AnalysisInputs {
    Raster dem;              // sliding surface: source removed, no deposit (CRS grid)
    Raster sourceThickness;  // same grid; empty (0 x 0) = no source raster (pre-event = dem)
    double originX = 0, originY = 0;  // local-frame origin (CRS coordinates of local (0, 0))
    int epsg = 0;
    double porosity = 0;  // of the source packing (source.h5)
    std::vector<double> radii;
    std::vector<std::int32_t> part;        // N, 1..P
    std::vector<double> snapshotTime;      // S
    std::vector<double> snapshotPosition;  // S x N x 3, local frame
    std::vector<double> snapshotVelocity;  // S x N x 3
    std::vector<double> snapshotVolumeFactor;  // S x N or empty: volume over the sphere's (entrainment)
    SimulationSeries series;
    bool hasCrown = false;
    double crownX = 0, crownY = 0, crownZ = 0;    // CRS, m
    std::vector<Point2> path;  // thalweg, CRS (the whole polyline, past the field toe)
    std::vector<ProfileLine> profiles;
};

struct AnalysisOptions {
    RunoutOptions runout;
    double outlineThickness = 0.5;  // m: the outline encloses cells at least this thick
    double durationSpeed = 1.0;     // m/s, of the mean particle speed
    double profileSpacing = 0;      // m; 0 = half a cell
};

struct AnalysisProducts {
    Raster depositThickness, preEventSurface, postEventDem, maxThickness, maxVelocity;
    std::vector<Polygon> outline;
    DepositBudget budget;
    RunoutMetrics runout;
    MotionMetrics motion;
    std::vector<Profile> profiles;
    std::vector<Raster> speedFields;    // one per snapshot
    std::vector<double> particleSpeed;  // S x N
    bool crownFromSite = false;
    nlohmann::json metrics(const AnalysisOptions& options) const;  // metrics.json content
};

// Throws rockslide::Error on inconsistent shapes (naming the simulation.h5 dataset).
AnalysisProducts analyseDeposit(const AnalysisInputs& in, const AnalysisOptions& options);

}  // namespace rockslide
