cmake_minimum_required(VERSION 3.16)
project(rearrange VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(REARRANGE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(REARRANGE_BUILD_BENCHMARKS "Build the benchmark programs" ON)
option(REARRANGE_BUILD_TESTS "Build the GoogleTest suites" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra -Wpedantic)
if(REARRANGE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(Threads REQUIRED)

# Where the public TRLB disk suite lives (tests and benchmarks skip when it is absent).
set(REARRANGE_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH "Public data sets")
set(REARRANGE_SCENES "${CMAKE_SOURCE_DIR}/scenes")

add_subdirectory(planner)
add_subdirectory(experiment)
add_subdirectory(robots)
add_subdirectory(sim)
# The renderer is its own library so that binaries without graphics never link OSMesa.
add_subdirectory(sim/render)
add_subdirectory(tools)
include(${CMAKE_SOURCE_DIR}/cmake/install.cmake)

if(REARRANGE_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(REARRANGE_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
