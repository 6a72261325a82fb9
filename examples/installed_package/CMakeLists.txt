# A program of one's own against an installed testbed, configured outside the source tree:
#   cmake -S examples/installed_package -B /tmp/mine -DCMAKE_PREFIX_PATH=/path/to/prefix
cmake_minimum_required(VERSION 3.16)
project(rearrange_installed_package_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(rearrange CONFIG REQUIRED)
add_executable(plan_and_execute plan_and_execute.cpp)
target_link_libraries(plan_and_execute PRIVATE rearrange::planner rearrange::sim)
