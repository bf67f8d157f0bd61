# Run at every build (pipeline/CMakeLists.txt): writes OUT from IN with the commit of the source
# tree SRC as it is now, "-dirty" appended when tracked files differ from it, so the version in
# every output's provenance is that of the code that was built (a commit taken at configure
# time goes stale as soon as a later commit is built in the same build folder). OUT is
# rewritten only when its text changes, so an unchanged tree recompiles nothing.
execute_process(COMMAND git rev-parse --short=12 HEAD
  WORKING_DIRECTORY ${SRC} OUTPUT_VARIABLE ROCKSLIDE_GIT_COMMIT RESULT_VARIABLE rc
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT rc EQUAL 0 OR NOT ROCKSLIDE_GIT_COMMIT)
  set(ROCKSLIDE_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD --
    WORKING_DIRECTORY ${SRC} RESULT_VARIABLE dirty ERROR_QUIET)
  if(dirty EQUAL 1)
    string(APPEND ROCKSLIDE_GIT_COMMIT "-dirty")
  endif()
endif()
set(PROJECT_VERSION ${VERSION})
configure_file(${IN} ${OUT} @ONLY)
