#pragma once
// A second landslide, not Wenjiagou and not the bundled chute, given the way a user gives one:
// GIS files in different CRSs. A valley in UTM zone 11N (EPSG:32611) that falls east at 28 deg
// and then 8 deg, bending north and back (centre line v = 350 + 80 sin(pi u / 1400) m); a
// release of two parts in a GeoPackage in longitude/latitude (EPSG:4326) with part, name and
// release_time_s attributes; a thickness raster on a grid of its own in EPSG:4326 with a
// thickness linear in the UTM coordinates (so its volume on the DEM's grid is known). The
// tests that read it: tests/unit/terrain_UserSite.cpp, tests/regression/cli_user_site.cpp.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "terrain/Raster.hpp"
#include "terrain/RasterIo.hpp"

namespace rockslide::testing {

struct SecondSite {
    static constexpr int kEpsg = 32611;
    static constexpr double kWest = 500000.0, kSouth = 4000000.0, kCell = 10.0;
    static constexpr int kCols = 140, kRows = 70;  // 1400 m x 700 m
    std::filesystem::path dem, release, thickness, points;

    // Two monitoring points on the centre line, written as GeoJSON in longitude/latitude:
    // "in-release" inside the lower part (u 215 m), "valley" far down the valley (u 900 m).
    static constexpr const char* kPointNames[2] = {"in-release", "valley"};
    static std::array<double, 2> pointUtm(int k) {
        const double u = k == 0 ? 215.0 : 900.0;
        return {kWest + u, kSouth + centreV(u)};
    }

    static double centreV(double u) { return 350.0 + 80.0 * std::sin(M_PI * u / 1400.0); }
    static double elevation(double u, double v) {
        const double t28 = std::tan(28.0 * M_PI / 180), t8 = std::tan(8.0 * M_PI / 180), t25 = std::tan(25.0 * M_PI / 180);
        const double along = u < 600 ? 1400.0 - t28 * u : 1400.0 - t28 * 600 - t8 * (u - 600);
        return along + t25 * std::max(0.0, std::abs(v - centreV(u)) - 30.0);
    }
    // The release thickness (m) at UTM (x, y): linear, 8 m at the upper end to 14 m at the lower.
    static double thicknessAt(double x, double y) { return 8.0 + 0.03 * (x - kWest - 60.0) + 0.0 * y; }
    // Part 1 (lower, released first) spans u 170..260 m, part 2 (upper) 60..170 m, each 35 m
    // either side of the centre line at its corners.
    static std::vector<std::array<double, 2>> partRingUtm(int part) {
        const double a = part == 1 ? 170.0 : 60.0, b = part == 1 ? 260.0 : 170.0;
        auto at = [](double u, double dv) { return std::array<double, 2>{kWest + u, kSouth + centreV(u) + dv}; };
        return {at(a, -35), at(b, -35), at(b, 35), at(a, 35)};
    }

    static std::string fmtCoord(double v) {
        char b[64];
        std::snprintf(b, sizeof b, "%.12f", v);
        return b;
    }

    static SecondSite write(const std::filesystem::path& folder) {
        SecondSite s;
        s.dem = folder / "valley_dem.tif";
        s.release = folder / "release.gpkg";
        s.thickness = folder / "release_thickness_wgs84.tif";
        Raster dem(kCols, kRows, kWest, kSouth + kRows * kCell, kCell);
        dem.setEpsg(kEpsg);
        dem.setCrsWkt(wktFromEpsg(kEpsg));
        for (int r = 0; r < kRows; ++r)
            for (int c = 0; c < kCols; ++c)
                dem.at(c, r) = elevation(dem.cellCenterX(c) - kWest, dem.cellCenterY(r) - kSouth);
        GeoTiffOptions tif;
        tif.unit = "m";
        writeGeoTiff(dem, s.dem, tif);

        std::vector<PolygonFeature> parts;
        const char* names[2] = {"lower", "upper"};
        for (int p = 1; p <= 2; ++p) {
            PolygonFeature f;
            f.ring = transformPoints(partRingUtm(p), kEpsg, 4326);
            f.integers["part"] = p;
            f.strings["name"] = names[p - 1];
            f.numbers["release_time_s"] = p == 1 ? 0.0 : 1.0;
            parts.push_back(f);
        }
        writePolygonsGpkg(parts, 4326, s.release, "release", {});

        // Thickness on a longitude/latitude grid of 0.0001 deg (about 9 m x 11 m) around the release.
        const auto sw = transformPoints({{kWest + 20, kSouth + 250}}, kEpsg, 4326).front();
        const auto ne = transformPoints({{kWest + 300, kSouth + 500}}, kEpsg, 4326).front();
        const double d = 1e-4;
        const int nc = static_cast<int>(std::ceil((ne[0] - sw[0]) / d)), nr = static_cast<int>(std::ceil((ne[1] - sw[1]) / d));
        Raster t(nc, nr, sw[0], sw[1] + nr * d, d);
        t.setEpsg(4326);
        t.setCrsWkt(wktFromEpsg(4326));
        std::vector<std::array<double, 2>> centres;
        for (int r = 0; r < nr; ++r)
            for (int c = 0; c < nc; ++c) centres.push_back({t.cellCenterX(c), t.cellCenterY(r)});
        const auto utm = transformPoints(centres, 4326, kEpsg);
        for (int r = 0; r < nr; ++r)
            for (int c = 0; c < nc; ++c) {
                const auto& q = utm[static_cast<std::size_t>(r) * nc + c];
                t.at(c, r) = thicknessAt(q[0], q[1]);
            }
        writeGeoTiff(t, s.thickness, tif);

        s.points = folder / "points.geojson";
        std::string features;
        for (int k = 0; k < 2; ++k) {
            const auto ll = transformPoints({pointUtm(k)}, kEpsg, 4326).front();
            features += std::string(k ? "," : "") + R"({"type":"Feature","properties":{"name":")" + kPointNames[k] +
                        R"("},"geometry":{"type":"Point","coordinates":[)" + fmtCoord(ll[0]) + "," + fmtCoord(ll[1]) +
                        "]}}";
        }
        std::ofstream(s.points) << R"({"type":"FeatureCollection","features":[)" << features << "]}";
        return s;
    }
};

}  // namespace rockslide::testing
