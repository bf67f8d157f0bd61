# Off-screen figures. The only folder that includes VTK rendering and OSMesa.
# OsMesaShim.cpp is not part of the library: each executable that renders compiles it in
# (the GL shims must be defined in the executable, see the file).
file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER srcs EXCLUDE REGEX "OsMesaShim\\.cpp$")
if(NOT srcs)
  set(srcs ${CMAKE_SOURCE_DIR}/cmake/empty.cpp)
endif()
add_library(rockslide_render STATIC ${srcs})
target_link_libraries(rockslide_render PUBLIC PkgConfig::OSMESA rockslide_terrain PRIVATE ${VTK_LIBRARIES} ${CMAKE_DL_LIBS})
target_compile_options(rockslide_render PRIVATE ${ROCKSLIDE_WARNINGS})
vtk_module_autoinit(TARGETS rockslide_render MODULES ${VTK_LIBRARIES})
