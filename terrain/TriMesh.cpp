#include "terrain/TriMesh.hpp"

namespace rockslide {

const char* surfaceIdName(SurfaceId id) {
    switch (id) {
        case SurfaceId::SlipSurface: return "slip_surface";
        case SurfaceId::SourceSlope: return "source_slope";
        case SurfaceId::ValleyFloor: return "valley_floor";
        case SurfaceId::ValleySide: return "valley_side";
        case SurfaceId::DepositZone: return "deposit_zone";
        case SurfaceId::RiverValley: return "river_valley";
        case SurfaceId::Other: return "other";
    }
    return "unknown";
}

}  // namespace rockslide
