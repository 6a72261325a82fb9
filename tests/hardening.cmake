# Hardening (issue 9): fuzz corpus replay, the bad-input catalogue, determinism and faults.
rearrange_add_test(fuzz_corpus_test fuzz_corpus_test.cpp ${CMAKE_SOURCE_DIR}/fuzz/targets.cpp)
target_link_libraries(fuzz_corpus_test PRIVATE rearrange::bench)
target_include_directories(fuzz_corpus_test PRIVATE ${CMAKE_SOURCE_DIR}/fuzz)
target_compile_definitions(fuzz_corpus_test PRIVATE REARRANGE_FUZZ_CORPUS="${CMAKE_SOURCE_DIR}/fuzz/corpus")
rearrange_add_test(bad_input_catalogue_test bad_input_catalogue_test.cpp)
rearrange_add_test(determinism_test determinism_test.cpp)
# Outputs never destroy what is at their path (issue 19).
rearrange_add_test(output_safety_test output_safety_test.cpp)
rearrange_add_sim_test(fault_test fault_test.cpp)
if(REARRANGE_SANITIZE)
  # wider wall-clock safety nets under the sanitizers (see the test's header)
  target_compile_definitions(fault_test PRIVATE REARRANGE_SANITIZE_BUILD)
endif()
# Bounded time (issue 19, part 4): generator and lattice simulate limits, the grid dependency graph.
rearrange_add_test(bounded_time_test bounded_time_test.cpp)
