#pragma once
// The erodible bed of basal entrainment (dem/entrainment/EntrainmentModule.hpp) between the
// terrain's rasters (north-up, in the DEM's CRS) and the engine's layer (local frame, row 0
// south): the layer from a depth raster on the DEM grid, and the eroded depth back as a raster.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "dem/entrainment/ErodibleLayer.hpp"
#include "terrain/Raster.hpp"

namespace rockslide {

// `depth` and `dem` on the same grid (m); the local frame's origin (originX, originY) is the
// CRS point at local (0, 0). The DEM's elevations become the layer's surface (for the lift tally).
dem::ErodibleLayer erodibleLayer(const Raster& depth, const Raster& dem, double originX, double originY);

// The erodible bed of a run, from terrain.site's folder: its depth from `depthRaster` (a file
// on any grid and CRS, `depthKey` names it in errors) or, when that is empty, per surface class
// of surface_ids.tif (`depthBySurface`: id -> m), on the grid of the site's dem.tif.
struct RunErodibleBed {
    Raster grid;               // terrain.site's dem.tif (the layer's grid and the erosion raster's)
    dem::ErodibleLayer layer;  // local frame
    double availableM3 = 0.0;  // erodible bulk volume
};
RunErodibleBed loadErodibleBed(const std::filesystem::path& siteDir, const std::string& depthRaster,
                               const std::string& depthKey, const std::map<int, double>& depthBySurface,
                               double originX, double originY);

// The source's bulk volume (m^3) as analyse counts it: the spheres' volume over 1 - porosity.
double sourceBulkVolume(const std::vector<double>& radius, double porosity);

// A per-cell array of the layer's grid (e.g. EntrainmentModule::erodedDepth()) as a raster on
// `grid` (the one the layer was made from).
Raster layerRaster(const std::vector<double>& cells, const Raster& grid);

}  // namespace rockslide
