# The diagnosis of a simulation against an observation (issue: where it misses the field, which
# unmodelled effect causes it): the observation format, the path frame (chainage s, offset l)
# and the mass along it, the misfit zones above the model's own noise floor.
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rockslide_diagnosis STATIC ${srcs})
target_link_libraries(rockslide_diagnosis PUBLIC rockslide_analysis rockslide_terrain rockslide_ensemble PRIVATE yaml-cpp)
target_compile_options(rockslide_diagnosis PRIVATE ${ROCKSLIDE_WARNINGS})
