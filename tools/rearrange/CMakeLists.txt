add_executable(rearrange
  main.cpp
  args.cpp
  camera_options.cpp
  plan_request.cpp
  tabletop_commands.cpp
  lattice_commands.cpp
  sim_commands.cpp
  render_commands.cpp
)
target_link_libraries(rearrange PRIVATE rearrange::planner rearrange::render rearrange::sim)
