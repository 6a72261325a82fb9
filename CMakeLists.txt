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
option(REARRANGE_BUILD_PYTHON "Build the Python module (pybind11, into build/python)" ON)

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

# The Python module (python/) links the static libraries into a shared object, so they are then
# compiled as position-independent code (below).
set(REARRANGE_PYTHON OFF)
if(REARRANGE_BUILD_PYTHON AND REARRANGE_SANITIZE)
  # A module built with ASan can only be loaded by a Python whose process starts with the ASan
  # runtime (LD_PRELOAD of libasan and a Python that tolerates LeakSanitizer's reports), not by
  # Debian's uninstrumented python3: sanitizer builds leave the module and its tests out.
  message(STATUS "Python module: skipped under REARRANGE_SANITIZE (python3 cannot load an ASan module)")
elseif(REARRANGE_BUILD_PYTHON)
  # Debian's interpreter, which python3-dev, python3-numpy and python3-pytest (tools/install-deps)
  # serve; a python3 earlier on PATH (pyenv, a virtual environment) may lack them. Another one:
  # -DPython3_EXECUTABLE=...
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_FOUND)
    find_package(pybind11 CONFIG QUIET)
  endif()
  if(Python3_FOUND AND pybind11_FOUND)
    set(REARRANGE_PYTHON ON)
  else()
    message(STATUS "Python module: skipped (pybind11 or the Python 3 headers not found; tools/install-deps installs pybind11-dev and python3-dev)")
  endif()
endif()

add_subdirectory(planner)
add_subdirectory(experiment)
add_subdirectory(robots)
add_subdirectory(sim)
# The renderer is its own library so that binaries without graphics never link OSMesa.
add_subdirectory(sim/render)
add_subdirectory(tools)
if(REARRANGE_PYTHON)
  set_target_properties(rearrange_planner rearrange_bench rearrange_robots rearrange_sim rearrange_render PROPERTIES
                        POSITION_INDEPENDENT_CODE ON)
  add_subdirectory(python)
endif()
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
