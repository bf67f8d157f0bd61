#pragma once
// DEM -> wall triangles by greedy insertion (Garland & Heckbert 1995, "Fast polygonal
// approximation of terrains and height fields", algorithm III): start from the raster's four
// corner samples, repeatedly insert the sample with the largest vertical error |z_dem - z_tin|
// into a Delaunay triangulation (Lawson flips, exact integer predicates on the sample grid)
// until the target triangle count is reached. Every sample of the full-resolution DEM (cell
// centres) is checked, so the reported max / RMS vertical errors are exact over the samples.
// Optionally a corridor (a buffer around the path polyline) is kept within corridorMaxErrorM:
// its worst sample is inserted first whenever it exceeds the bound, the rest of the budget goes
// where the error is largest; if the corridor alone needs more, the count exceeds the target.
#include <vector>

#include "terrain/Polyline.hpp"
#include "terrain/Raster.hpp"
#include "terrain/TriMesh.hpp"

namespace rockslide {

struct TinOptions {
    int targetTriangles = 13146;
    std::vector<Point2> corridor;      // CRS polyline (e.g. the thalweg path); empty = none
    double corridorBufferM = 0.0;      // half-width of the corridor
    double corridorMaxErrorM = 0.0;    // vertical error bound inside it (0 = no corridor pass)
};

struct TinResult {
    TriMesh mesh;                // vertices in the LOCAL frame (x - originX, y - originY, z)
    double originX = 0, originY = 0;
    double maxErrorM = 0, rmsErrorM = 0;     // over every DEM sample
    double corridorMaxErrorM = 0;            // over the samples in the corridor (0 if none)
    int corridorSamples = 0;
    bool corridorBoundMet = true;
    int samples = 0;
};

TinResult meshDemGreedy(const Raster& dem, const TinOptions& options);

// Surface id of each triangle: the class raster (CRS grid, SurfaceId values) at the centroid;
// outside it -> Other.
void assignSurfaceIds(TinResult& tin, const Raster& surfaceClass);
// Without a site: by the triangle's tilt (> steepDeg -> ValleySide, else ValleyFloor).
void assignSurfaceIdsBySlope(TinResult& tin, double steepDeg = 30.0);

}  // namespace rockslide
