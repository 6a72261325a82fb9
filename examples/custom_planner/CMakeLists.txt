# A planner of one's own, built against the installed testbed from a folder outside the source tree:
#   cmake -S examples/custom_planner -B /tmp/mine -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build /tmp/mine && /tmp/mine/compare_with_trlb examples/custom_planner/sweep.json /tmp/greedy.jsonl
cmake_minimum_required(VERSION 3.16)
project(rearrange_custom_planner_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(rearrange CONFIG REQUIRED)
add_executable(compare_with_trlb compare_with_trlb.cpp greedy_buffer.cpp)
target_link_libraries(compare_with_trlb PRIVATE rearrange::bench rearrange::sim)
