#include "run/EntrainmentLayer.hpp"

#include <cmath>
#include <numbers>

#include "pipeline/Errors.hpp"
#include "terrain/ErodibleDepth.hpp"
#include "terrain/RasterIo.hpp"

namespace rockslide {

dem::ErodibleLayer erodibleLayer(const Raster& depth, const Raster& dem, double originX, double originY) {
    if (depth.cols() != dem.cols() || depth.rows() != dem.rows() || depth.cellSize() != dem.cellSize())
        throw Error("erodibleLayer: the depth raster is not on the DEM's grid");
    dem::ErodibleLayer l;
    l.nx = depth.cols();
    l.ny = depth.rows();
    l.dx = l.dy = depth.cellSize();
    l.x0 = depth.minX() - originX;
    l.y0 = depth.minY() - originY;
    l.depth.resize(static_cast<std::size_t>(l.cells()));
    l.surface.resize(l.depth.size());
    for (int row = 0; row < l.ny; ++row)      // layer row 0 = the raster's last (southern) row
        for (int col = 0; col < l.nx; ++col) {
            const std::size_t k = static_cast<std::size_t>(row) * l.nx + col;
            const double d = depth.at(col, l.ny - 1 - row), z = dem.at(col, l.ny - 1 - row);
            l.depth[k] = std::isfinite(d) && d > 0.0 && std::isfinite(z) ? d : 0.0;
            l.surface[k] = std::isfinite(z) ? z : 0.0;
        }
    return l;
}

Raster layerRaster(const std::vector<double>& cells, const Raster& grid) {
    if (cells.size() != grid.data().size()) throw Error("layerRaster: the array is not the grid's size");
    Raster out = grid.likeThis(0.0);
    const int nx = grid.cols(), ny = grid.rows();
    for (int row = 0; row < ny; ++row)
        for (int col = 0; col < nx; ++col) out.at(col, ny - 1 - row) = cells[static_cast<std::size_t>(row) * nx + col];
    return out;
}

RunErodibleBed loadErodibleBed(const std::filesystem::path& siteDir, const std::string& depthRaster,
                               const std::string& depthKey, const std::map<int, double>& depthBySurface,
                               double originX, double originY) {
    RunErodibleBed bed;
    bed.grid = readRaster(siteDir / "dem.tif");
    Raster depth;
    if (!depthRaster.empty()) {
        depth = erodibleDepthFromRaster(depthRaster, bed.grid, depthKey);
    } else {
        const Raster classes = readRaster(siteDir / "surface_ids.tif");
        if (classes.cols() != bed.grid.cols() || classes.rows() != bed.grid.rows())
            throw IoError((siteDir / "surface_ids.tif").string(), "is not on the grid of dem.tif", "rerun terrain.site");
        depth = erodibleDepthBySurface(classes, depthBySurface);
    }
    bed.layer = erodibleLayer(depth, bed.grid, originX, originY);
    for (double d : bed.layer.depth) bed.availableM3 += d * bed.layer.cellArea();
    return bed;
}

double sourceBulkVolume(const std::vector<double>& radius, double porosity) {
    double solid = 0.0;
    for (double r : radius) solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
    return solid / (1.0 - porosity);
}

}  // namespace rockslide
