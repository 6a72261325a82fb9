# Benchmark programs: they print their figures; none of them is a test.
function(rearrange_add_benchmark name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rearrange::planner benchmark::benchmark Threads::Threads)
  target_compile_definitions(${name} PRIVATE REARRANGE_SHARED_DATA="${REARRANGE_SHARED_DATA}")
endfunction()

rearrange_add_benchmark(validator_bench validator_bench.cpp)
rearrange_add_benchmark(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE rearrange::render)
target_compile_definitions(render_bench PRIVATE REARRANGE_SCENES="${REARRANGE_SCENES}")
rearrange_add_benchmark(trlb_bench trlb_bench.cpp)
rearrange_add_benchmark(search_bench search_bench.cpp)
