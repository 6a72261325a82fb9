# Experiments: `rearrange bench` specs, logs, shards, resume; every smoke spec.
rearrange_add_test(bench_test bench_test.cpp)
target_link_libraries(bench_test PRIVATE rearrange::bench)
# Two writers, runs killed from outside, a kill-and-resume soak, edited logs.
rearrange_add_test(bench_reliability_test bench_reliability_test.cpp)
# External planners in any language: the command protocol and every way a command can fail.
rearrange_add_test(bench_external_test bench_external_test.cpp)

find_program(REARRANGE_BASH bash)
if(REARRANGE_BASH)
  # tools/plot on smoke logs of both families (skips without python3-matplotlib).
  add_test(NAME BenchPlotSmoke
           COMMAND ${REARRANGE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/bench_plot_test.sh
                   $<TARGET_FILE:rearrange> ${CMAKE_SOURCE_DIR})
  set_tests_properties(BenchPlotSmoke PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
  # tools/plot on a spec of one's own: groups by every varying axis; the Planner Arena export.
  add_test(NAME BenchPlotGroups
           COMMAND ${REARRANGE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/bench_plot_groups_test.sh
                   $<TARGET_FILE:rearrange> ${CMAKE_SOURCE_DIR})
  set_tests_properties(BenchPlotGroups PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)
  # The Slurm job array on a single-node cluster started for the test (label "slurm", ~15 s).
  # It installs slurm-wlm and munge through apt when they are missing, and skips (exit 77)
  # where it cannot install or start them; bounded by its timeout.
  add_test(NAME SlurmJobArraySweep
           COMMAND ${REARRANGE_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/bench_slurm_test.sh
                   $<TARGET_FILE:rearrange> ${CMAKE_SOURCE_DIR})
  set_tests_properties(SlurmJobArraySweep PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 420 LABELS slurm)
endif()
