file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(rockslide_pipeline STATIC ${srcs})
target_include_directories(rockslide_pipeline PUBLIC ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(rockslide_pipeline
  PUBLIC fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp hdf5::hdf5)
target_compile_options(rockslide_pipeline PRIVATE ${ROCKSLIDE_WARNINGS})
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/Version.hpp.in ${CMAKE_BINARY_DIR}/generated/pipeline/Version.hpp @ONLY)
