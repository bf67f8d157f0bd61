cmake_minimum_required(VERSION 3.22)
project(rockslide VERSION 0.1.0 LANGUAGES C CXX)

# Layering (each folder one library; a folder may only link the ones above it):
#   pipeline  (config, options, registry, runner, provenance, HDF5/JSON output helpers)
#   dem       (the particle engine: Eigen + OpenMP only, no GDAL, no VTK)
#   terrain   (DEM raster I/O — the only place that includes GDAL — sites, meshing, rasters)
#   render    (off-screen figures — the only place that includes VTK rendering / OSMesa)
#   run       (one avalanche run over the engine: set-up, settling, the run loop, run metrics,
#              simulation.h5; links dem, terrain and pipeline)
#   analysis  (deposit, run-out, motion metrics, profiles, scores: what analyse computes)
#   diagnosis (the observation format, the path frame, misfit zones: where a run misses the field)
#   ensemble  (many pipeline runs from one config: the Table 4 sweep, the back-analysis)
#   stages    (thin pipeline adapters over the libraries above)
#   app       (the `rockslide` CLI over all of them; the pipeline library knows no stage)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ROCKSLIDE_BUILD_TESTS "Build the test suite" ON)
option(ROCKSLIDE_BUILD_BENCH "Build the benchmarks" ON)
option(ROCKSLIDE_TSAN "Build with ThreadSanitizer" OFF)
option(ROCKSLIDE_NATIVE "Compile for this CPU (-march=native); off for portable builds" OFF)

if(ROCKSLIDE_TSAN)
  add_compile_options(-fsanitize=thread -g)
  add_link_options(-fsanitize=thread)
endif()
if(ROCKSLIDE_NATIVE)
  add_compile_options(-march=native)
endif()

find_package(Eigen3 3.3 REQUIRED CONFIG)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(GDAL REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
# Ensembles over the ranks of an mpirun job (ensemble/MpiSlots.hpp); Open MPI from Debian.
find_package(MPI REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(VTK 9.1 REQUIRED COMPONENTS
  CommonCore CommonDataModel CommonExecutionModel CommonColor CommonTransforms
  FiltersCore FiltersGeneral FiltersGeometry FiltersSources FiltersModeling
  IOXML IOImage IOCore
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation RenderingContext2D
  RenderingContextOpenGL2 ChartsCore ViewsContext2D InteractionStyle ImagingCore)

# The code version recorded in every output's provenance: pipeline/CMakeLists.txt.

set(ROCKSLIDE_WARNINGS -Wall -Wextra -Wpedantic -Wno-unused-parameter -Wno-restrict)

add_subdirectory(pipeline)
add_subdirectory(dem)
add_subdirectory(terrain)
add_subdirectory(render)
add_subdirectory(run)
add_subdirectory(analysis)
add_subdirectory(diagnosis)
add_subdirectory(ensemble)
add_subdirectory(stages)
add_subdirectory(app)

if(ROCKSLIDE_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(ROCKSLIDE_BUILD_BENCH AND EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
