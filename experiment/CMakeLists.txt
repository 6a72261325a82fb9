# rearrange_bench: the experiment runner. Specs (planners x sizes x limits x seeds), each run
# isolated in a forked child, resumable JSON Lines logs, shards and their merge, external
# planners in any language. Planner-only: no physics, no graphics.
add_library(rearrange_bench
  src/spec.cpp
  src/run.cpp
  src/external.cpp
  src/log.cpp
  src/sweep.cpp
)
add_library(rearrange::bench ALIAS rearrange_bench)
target_include_directories(rearrange_bench PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:include>)
target_link_libraries(rearrange_bench PUBLIC rearrange::planner PRIVATE Threads::Threads)
