#pragma once
// What tests that write files share: a fresh, empty folder of their own under the temp
// directory (rockslide_<name>_<pid>: tests run as separate processes under ctest -j), and the
// EPSG:32648 (UTM 48N, Wenjiagou's) grid that observation and reprojection tests build on.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "terrain/Raster.hpp"
#include "terrain/RasterIo.hpp"

namespace rockslide::testing {

inline std::filesystem::path freshScratchDir(const std::string& name) {
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("rockslide_" + name + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

// cols x rows cells of `cell` m, west and north edges given, in EPSG:32648, filled with 0.
inline Raster utm48Grid(int cols, int rows, double west, double north, double cell) {
    Raster grid(cols, rows, west, north, cell, 0.0);
    grid.setEpsg(32648);
    grid.setCrsWkt(wktFromEpsg(32648));
    return grid;
}

}  // namespace rockslide::testing
