#pragma once
// A user's DEM as it comes from a download: a GeoTIFF in EPSG:4326 (WGS 84 longitude,
// latitude), 1 arc-second cells, a smooth relief and a 6-cell nodata hole in its interior.
// Reprojected to its UTM zone it leaves nodata wedges along every edge: the tilt of the
// meridians in the zone (grid convergence, about dlon * sin(lat) = 2 deg here, 2.9 deg west of
// zone 11's central meridian at 45 deg N) turns the lon/lat rectangle against the UTM grid.
#include <array>
#include <cmath>
#include <filesystem>

#include "terrain/Raster.hpp"
#include "terrain/RasterIo.hpp"

namespace rockslide::testing {

struct GeographicDem {
    static constexpr double kArcSecond = 1.0 / 3600.0;
    static constexpr int kCols = 216, kRows = 180;    // 0.06 deg x 0.05 deg: about 4.7 km x 5.6 km
    static constexpr double kWest = -119.90, kNorth = 45.05;
    static constexpr int kHoleCol = 100, kHoleRow = 80;  // the hole: 3 columns x 2 rows from here
    static constexpr int kUtmEpsg = 32611;

    static double west() { return kWest; }
    static double east() { return kWest + kCols * kArcSecond; }
    static double north() { return kNorth; }
    static double south() { return kNorth - kRows * kArcSecond; }

    // A valley draining south-west between two ridges, 1,200 to about 2,000 m: smooth, so the
    // bilinear reprojection and the hole's fill are close to the field itself.
    static double elevation(double lon, double lat) {
        const double u = (lon - kWest) / (kCols * kArcSecond), v = (kNorth - lat) / (kRows * kArcSecond);  // 0..1
        return 1200.0 + 500.0 * (1.0 - v) + 250.0 * u + 120.0 * std::cos(2.0 * M_PI * u) * std::sin(M_PI * v);
    }

    static Raster raster() {
        Raster geo(kCols, kRows, kWest, kNorth, kArcSecond);
        geo.setEpsg(4326);
        for (int r = 0; r < kRows; ++r)
            for (int c = 0; c < kCols; ++c)
                geo.at(c, r) = elevation(kWest + (c + 0.5) * kArcSecond, kNorth - (r + 0.5) * kArcSecond);
        for (int r = kHoleRow; r < kHoleRow + 2; ++r)
            for (int c = kHoleCol; c < kHoleCol + 3; ++c) geo.at(c, r) = std::nan("");
        return geo;
    }

    static std::filesystem::path write(const std::filesystem::path& file) {
        writeGeoTiff(raster(), file);
        return file;
    }

    // The largest axis-aligned rectangle inside the footprint, from its corners in UTM: the inner
    // of the two west corners, the inner of the two east ones, and so on. The footprint is a
    // rectangle turned by the convergence (its edges bow by well under a metre over these km).
    static std::array<double, 4> inscribedUtm() {
        const auto p = transformPoints({{west(), south()}, {east(), south()}, {west(), north()}, {east(), north()}},
                                       4326, kUtmEpsg);
        return {std::max(p[0][0], p[2][0]), std::max(p[0][1], p[1][1]), std::min(p[1][0], p[3][0]),
                std::min(p[2][1], p[3][1])};
    }
};

}  // namespace rockslide::testing
