# libFuzzer targets for the loaders, validators and the TRLB importer (tools/fuzz builds and runs
# them). A project of its own, built with clang: rearrange_planner is compiled here with
# -fsanitize=fuzzer-no-link,address,undefined, and each target links libFuzzer's main.
#   CC=clang CXX=clang++ cmake -S fuzz -B build-fuzz && cmake --build build-fuzz
cmake_minimum_required(VERSION 3.16)
project(rearrange_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# -O1 and line tables only: quick to build, fast enough to fuzz, and reports still have lines
set(CMAKE_CXX_FLAGS_FUZZ "-O1 -gline-tables-only" CACHE STRING "Flags of the Fuzz build type")
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Fuzz CACHE STRING "Build type" FORCE)
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "libFuzzer needs clang: configure with CXX=clang++ (Debian's clang)")
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
# every report is fatal, so the fuzzer stops at the first one
add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                    -fno-omit-frame-pointer)
add_link_options(-fsanitize=address,undefined)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(Threads REQUIRED)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../planner planner)

set(REARRANGE_FUZZ_TARGETS tabletop_instance tabletop_plan lattice_instance lattice_plan
    tabletop_validator lattice_validator trlb_import bench_spec bench_log)
add_subdirectory(${CMAKE_CURRENT_SOURCE_DIR}/../experiment experiment)
add_library(rearrange_fuzz_targets STATIC targets.cpp)
target_link_libraries(rearrange_fuzz_targets PUBLIC rearrange::bench)
foreach(t ${REARRANGE_FUZZ_TARGETS})
  add_executable(fuzz_${t} entry.cpp)
  target_compile_definitions(fuzz_${t} PRIVATE REARRANGE_FUZZ_TARGET="${t}")
  target_link_libraries(fuzz_${t} PRIVATE rearrange_fuzz_targets)
  target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
endforeach()
