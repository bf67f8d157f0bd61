#pragma once
// A triangulated terrain surface (the simulation's walls), free of GDAL and VTK.
// Triangles are counter-clockwise seen from above, so their normals point up.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace rockslide {

// Surface ids: which part of the terrain a triangle belongs to, so friction can differ by
// surface. Kept small and stable: they are written into mesh files.
enum class SurfaceId : std::int32_t {
    SlipSurface = 0,   // the source's slip plane (under the source)
    SourceSlope = 1,   // the rest of the steep source slope
    ValleyFloor = 2,   // gully / thalweg bed
    ValleySide = 3,    // the valley's flanks
    DepositZone = 4,   // runout / deposit area near the exit
    RiverValley = 5,   // the Mianyuan river valley
    Other = 6,
};
const char* surfaceIdName(SurfaceId id);
constexpr int kSurfaceIdCount = static_cast<int>(SurfaceId::Other) + 1;

struct TriMesh {
    std::vector<Eigen::Vector3d> vertices;          // m, projected CRS (x east, y north, z up)
    std::vector<std::array<std::int32_t, 3>> triangles;
    std::vector<std::int32_t> surfaceIds;           // one per triangle (a SurfaceId value)
};

}  // namespace rockslide
