# Runs of many pipelines from one base config: the paper's Table 4 sweep and the wall-friction
# back-analysis (a bracketing root search over run-out), as child processes on this machine or
# over the ranks of an mpirun job. Pipelines run through the framework's
# Runner with the registry the caller passes, so this library knows no stage.
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rockslide_ensemble STATIC ${srcs})
target_link_libraries(rockslide_ensemble PUBLIC rockslide_pipeline PRIVATE yaml-cpp MPI::MPI_C)
target_compile_options(rockslide_ensemble PRIVATE ${ROCKSLIDE_WARNINGS})
