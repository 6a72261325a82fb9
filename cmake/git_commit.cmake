# Writes OUTPUT, a header defining REARRANGE_GIT_COMMIT: the commit the sources are at when the
# build runs, "-dirty" when tracked files differ from it, "unknown" outside a git checkout. Run
# at every build (planner/CMakeLists.txt), it rewrites OUTPUT only when the text changes, so an
# unchanged commit recompiles nothing.
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY "${SOURCE_DIR}"
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git diff --quiet HEAD WORKING_DIRECTORY "${SOURCE_DIR}"
                RESULT_VARIABLE dirty ERROR_QUIET)
if(NOT commit)
  set(commit unknown)
elseif(dirty)
  string(APPEND commit "-dirty")
endif()
set(text "#define REARRANGE_GIT_COMMIT \"${commit}\"\n")
set(old "")
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUTPUT}" "${text}")
endif()
