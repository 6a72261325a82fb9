add_executable(rearrange
  main.cpp
  args.cpp
  evidence_options.cpp
  plan_request.cpp
  tabletop_commands.cpp
  lattice_commands.cpp
  lattice_sim_command.cpp
  sim_commands.cpp
  render_commands.cpp
  bench_commands.cpp
  bench_spec.cpp
  bench_external.cpp
  bench_run.cpp
  bench_log.cpp
)
target_link_libraries(rearrange PRIVATE rearrange::planner rearrange::render rearrange::sim)

# Experiment logs record the commit they were built from (at configure time; "-dirty" when the
# tree had changes then).
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                OUTPUT_VARIABLE REARRANGE_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
execute_process(COMMAND git diff --quiet HEAD WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
                RESULT_VARIABLE REARRANGE_GIT_DIRTY ERROR_QUIET)
if(NOT REARRANGE_GIT_COMMIT)
  set(REARRANGE_GIT_COMMIT unknown)
elseif(REARRANGE_GIT_DIRTY)
  string(APPEND REARRANGE_GIT_COMMIT "-dirty")
endif()
set_property(SOURCE bench_log.cpp main.cpp APPEND PROPERTY COMPILE_DEFINITIONS
             REARRANGE_GIT_COMMIT="${REARRANGE_GIT_COMMIT}" REARRANGE_VERSION="${PROJECT_VERSION}")
