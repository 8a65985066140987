# Writes the provenance header (version, git SHA) from its template, at every build: a
# configure-time SHA goes stale in an incremental build, and result records would name a
# commit that did not build them. configure_file rewrites the header only when its text
# changes, so an unchanged commit recompiles nothing. "-dirty" marks uncommitted changes to
# tracked files.
#   cmake -DSOURCE_DIR=... -DINPUT=version.h.in -DOUTPUT=version.h -DPROJECT_VERSION=... -P GitVersion.cmake
execute_process(COMMAND git rev-parse --short=12 HEAD
                WORKING_DIRECTORY ${SOURCE_DIR}
                OUTPUT_VARIABLE VANTAGE_GIT_SHA OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE sha_status ERROR_QUIET)
if(sha_status OR NOT VANTAGE_GIT_SHA)
  set(VANTAGE_GIT_SHA "unknown")
else()
  execute_process(COMMAND git diff --quiet HEAD --
                  WORKING_DIRECTORY ${SOURCE_DIR}
                  RESULT_VARIABLE dirty ERROR_QUIET)
  if(dirty)
    string(APPEND VANTAGE_GIT_SHA "-dirty")
  endif()
endif()
configure_file(${INPUT} ${OUTPUT} @ONLY)
