# The subcommands and their declarations, in a library so that the tests can walk the command
# tree (tests/cli_help_test.cpp); the program is main.cpp over it.
find_package(CLI11 CONFIG REQUIRED)
add_library(rearrange_cli STATIC
  cli.cpp
  commands.cpp
  evidence_options.cpp
  plan_request.cpp
  tabletop_commands.cpp
  stands_command.cpp
  lattice_commands.cpp
  lattice_sim_command.cpp
  sim_commands.cpp
  rollout_commands.cpp
  render_commands.cpp
  lattice_render_command.cpp
  bench_commands.cpp
)
target_include_directories(rearrange_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(rearrange_cli PUBLIC CLI11::CLI11 rearrange::planner rearrange::bench rearrange::render
                                           rearrange::sim)
add_executable(rearrange main.cpp)
target_link_libraries(rearrange PRIVATE rearrange_cli)
