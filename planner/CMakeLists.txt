# rearrange_planner: problem formats, cost models, validators, generators and planners.
# Free of physics and graphics: Eigen and nlohmann-json only.
# Each family lists its sources in its own file, so work on one never touches the other.
include(${CMAKE_CURRENT_SOURCE_DIR}/src/tabletop/sources.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/src/lattice/sources.cmake)

add_library(rearrange_planner
  ${REARRANGE_TABLETOP_SOURCES}
  ${REARRANGE_LATTICE_SOURCES}
  src/common/file_io.cpp
  src/common/json_reader.cpp
  src/common/options.cpp
)
add_library(rearrange::planner ALIAS rearrange_planner)
target_include_directories(rearrange_planner PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rearrange_planner PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json)
target_compile_features(rearrange_planner PUBLIC cxx_std_17)
