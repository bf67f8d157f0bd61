# The diagnosis of a simulation against an observation (docs/diagnosis.md): the observation
# format, the path frame (chainage s, offset l) and the mass along it, the misfit zones above the
# model's own noise floor, the features and chi2, the candidates' fit and ranking
# (rockslide_diagnosis, no rendering, no processes); and the `diagnose` / `twin` commands over it
# (rockslide_diagnose_command: child runs through ensemble/ProcessPool, figures through render/).
file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(FILTER srcs EXCLUDE REGEX "(DiagnoseCommand|DiagnosisFigures)\\.cpp$")
add_library(rockslide_diagnosis STATIC ${srcs})
target_link_libraries(rockslide_diagnosis PUBLIC rockslide_analysis rockslide_terrain PRIVATE yaml-cpp)
target_compile_options(rockslide_diagnosis PRIVATE ${ROCKSLIDE_WARNINGS})
add_library(rockslide_diagnose_command STATIC DiagnoseCommand.cpp DiagnosisFigures.cpp)
target_link_libraries(rockslide_diagnose_command PUBLIC rockslide_diagnosis rockslide_ensemble rockslide_render)
target_compile_options(rockslide_diagnose_command PRIVATE ${ROCKSLIDE_WARNINGS})
