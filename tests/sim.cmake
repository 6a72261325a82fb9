# Robot models, kinematics and physics execution (robots/, sim/).
function(rearrange_add_sim_test name)
  rearrange_add_test(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rearrange::sim rearrange::robots)
endfunction()

rearrange_add_sim_test(robots_kinematics_test robots_kinematics_test.cpp)
rearrange_add_sim_test(sim_motion_test sim_motion_test.cpp)
rearrange_add_sim_test(sim_execution_test sim_execution_test.cpp)
rearrange_add_sim_test(sim_evidence_test sim_evidence_test.cpp)
target_link_libraries(sim_evidence_test PRIVATE rearrange::render)
