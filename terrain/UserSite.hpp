#pragma once
// A user's landslide from GIS files, as r.avaflow and RAMMS take a release area and a release
// thickness: the DEM, the release polygons (any number of parts), the release thickness (a
// raster, a uniform value, or a slip-surface raster under a pre-event DEM), optionally the
// path and profile lines; everything in any CRS GDAL/OGR reads, brought onto the DEM's grid.
// The result is the same SiteData the bundled sites produce, so every stage downstream reads
// one form. Every input is checked against the DEM before anything is packed: each failure is
// one IoError naming the file, the config key and the fix. See docs/your-landslide.md.
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "terrain/DemIngest.hpp"
#include "terrain/SiteData.hpp"

namespace rockslide {

struct UserSiteSpec {
    std::filesystem::path dem;
    DemIngestOptions ingest;  // reprojection, crop and hole filling of the DEM
    std::filesystem::path release;
    std::string releaseLayer;          // "" = the file's first layer
    std::string partField = "part";    // features with equal values form one part; absent: one part per feature
    // Exactly one of the three thickness inputs.
    std::optional<std::filesystem::path> thicknessRaster;  // vertical thickness on top of the DEM, m
    std::optional<double> uniformThicknessM;               // vertical thickness on top of the DEM, m
    std::optional<std::filesystem::path> slipSurface;      // elevation of the slip surface under a pre-event DEM, m
    std::optional<std::filesystem::path> path;             // a polyline; none: derived from the DEM
    std::optional<std::filesystem::path> profiles;         // lines with an optional 'name'; none: three sections across the path
    std::optional<std::filesystem::path> points;           // monitoring points with an optional 'name'; none: no points
    // Per-part overrides (empty: the release file's attributes, else 0 s and at rest).
    std::vector<double> releaseTimesS;
    std::vector<std::array<double, 3>> initialVelocities;  // east, north, up, m/s
    std::string keyPrefix = "terrain.site";                // for error messages
};

// The DEM ingested with spec.ingest, then everything else onto its grid (see the header
// comment). `report` (if given) receives what was read and derived: parts, cells, volumes, the
// path's origin (given or derived), the thickness input, the crop.
SiteData buildUserSite(const UserSiteSpec& spec, nlohmann::json* report = nullptr);

// The site written as the GIS files a user gives (dem.tif, release.geojson with the part, name,
// release_time_s, vx/vy/vz_m_s and monitors attributes, release_thickness.tif, path.geojson,
// profiles.geojson, points.geojson) into `folder`: what terrain.site writes for every kind. A bundled site is
// read back from these files by buildUserSite, and a user can start from them.
void writeSiteInputs(const SiteData& site, const std::filesystem::path& folder,
                     const std::map<std::string, std::string>& metadata);

}  // namespace rockslide
