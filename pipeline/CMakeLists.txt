file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rockslide_pipeline STATIC ${srcs})
target_include_directories(rockslide_pipeline PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rockslide_pipeline
  PUBLIC fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp hdf5::hdf5)
target_compile_options(rockslide_pipeline PRIVATE ${ROCKSLIDE_WARNINGS})
# The version header, with the commit of the tree being built (cmake/GitVersion.cmake, run at
# every build; the header changes only when the commit does).
set(version_args -DSRC=${CMAKE_SOURCE_DIR} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/Version.hpp.in
  -DOUT=${CMAKE_BINARY_DIR}/generated/pipeline/Version.hpp -DVERSION=${PROJECT_VERSION})
execute_process(COMMAND ${CMAKE_COMMAND} ${version_args} -P ${CMAKE_SOURCE_DIR}/cmake/GitVersion.cmake)
add_custom_target(rockslide_version
  COMMAND ${CMAKE_COMMAND} ${version_args} -P ${CMAKE_SOURCE_DIR}/cmake/GitVersion.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/pipeline/Version.hpp VERBATIM)
add_dependencies(rockslide_pipeline rockslide_version)
