# rearrange_planner: problem formats, cost models, validators, generators and planners.
# Free of physics and graphics: Eigen, nlohmann-json and GLPK (lattice assignment ILP) only.
# Each family lists its sources in its own file, so work on one never touches the other.
include(${CMAKE_CURRENT_SOURCE_DIR}/src/tabletop/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/src/lattice/sources.cmake)

add_library(rearrange_planner
  ${REARRANGE_TABLETOP_SOURCES}
  ${REARRANGE_LATTICE_SOURCES}
  src/common/build_info.cpp
  src/common/external_command.cpp
  src/common/file_io.cpp
  src/common/json_reader.cpp
  src/common/options.cpp
  src/common/solve_result.cpp
)
add_library(rearrange::planner ALIAS rearrange_planner)
target_include_directories(rearrange_planner PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:include>)
# The planners' internal headers (TRLB's running-buffer search, STRAP's open list, the lattice
# DP merge, ...) live beside their sources: not installed, not part of the API.
target_include_directories(rearrange_planner PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(rearrange_planner PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
# GLPK solves the lattice `dp` planner's cycle-to-buffer assignment ILP (libglpk-dev).
find_path(GLPK_INCLUDE_DIR glpk.h)
find_library(GLPK_LIBRARY glpk)
if(NOT GLPK_INCLUDE_DIR OR NOT GLPK_LIBRARY)
  message(FATAL_ERROR "GLPK not found: install libglpk-dev (tools/install-deps)")
endif()
target_include_directories(rearrange_planner PRIVATE ${GLPK_INCLUDE_DIR})
target_link_libraries(rearrange_planner PRIVATE ${GLPK_LIBRARY})
target_compile_features(rearrange_planner PUBLIC cxx_std_17)

# The build says which commit it was built from (at build time, not configure time; "-dirty"
# when tracked files had changes): `rearrange --version` and experiment log headers.
set(REARRANGE_GIT_COMMIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/rearrange_git_commit.h)
add_custom_target(rearrange_git_commit
                  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}
                          -DOUTPUT=${REARRANGE_GIT_COMMIT_HEADER}
                          -P ${CMAKE_CURRENT_LIST_DIR}/../cmake/git_commit.cmake
                  BYPRODUCTS ${REARRANGE_GIT_COMMIT_HEADER}
                  COMMENT "" VERBATIM)
add_dependencies(rearrange_planner rearrange_git_commit)
set_property(SOURCE src/common/build_info.cpp APPEND PROPERTY INCLUDE_DIRECTORIES
             ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_property(SOURCE src/common/build_info.cpp APPEND PROPERTY OBJECT_DEPENDS
             ${REARRANGE_GIT_COMMIT_HEADER})
if(rearrange_VERSION)  # unset when a side project (fuzz/) builds this folder
  set_property(SOURCE src/common/build_info.cpp APPEND PROPERTY COMPILE_DEFINITIONS
               REARRANGE_VERSION="${rearrange_VERSION}")
endif()
