# The `rockslide` command line: the one place that knows every stage (stages/StageList.cpp),
# the sweep and back-analysis drivers and the engine benchmark; the pipeline library under it
# knows no stage. Rendering through OSMesa needs two GL shims defined in the executable itself
# (see render/OsMesaShim.cpp), hence ENABLE_EXPORTS and OSMesa first on the link line.
add_executable(rockslide main.cpp BenchWenjiagou.cpp ${CMAKE_SOURCE_DIR}/render/OsMesaShim.cpp)
target_link_libraries(rockslide PRIVATE PkgConfig::OSMESA rockslide_stages rockslide_ensemble rockslide_diagnose_command CLI11::CLI11 ${CMAKE_DL_LIBS})
# At build/rockslide, where the README, scripts and CI call it.
set_target_properties(rockslide PROPERTIES ENABLE_EXPORTS ON RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options(rockslide PRIVATE ${ROCKSLIDE_WARNINGS})
# `rockslide bench wenjiagou`'s default config: the source tree's configs/reduced.yaml.
target_compile_definitions(rockslide PRIVATE ROCKSLIDE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
