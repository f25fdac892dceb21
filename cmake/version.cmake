# Writes the git commit into version.cpp at build time; the file is rewritten
# only when the commit changes, so a commit recompiles one source, not all.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE HIBMPM_GIT_SHA OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT HIBMPM_GIT_SHA)
  set(HIBMPM_GIT_SHA "unknown")
endif()
configure_file(${SOURCE_DIR}/src/util/version.cpp.in ${OUTPUT} @ONLY)
