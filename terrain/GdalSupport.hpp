#pragma once
// Internal to terrain/: GDAL set-up shared by the .cpp files that include GDAL.
#include <string>

namespace rockslide::gdal {

// Registers drivers once and installs a quiet error handler (messages are collected and put
// into our exceptions instead of being printed).
void ensureInitialised();
// The last GDAL/CPL error message ("" if none), and reset it.
std::string takeLastError();

}  // namespace rockslide::gdal
