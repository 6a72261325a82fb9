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
)
target_link_libraries(rearrange PRIVATE rearrange::planner rearrange::bench rearrange::render rearrange::sim)

