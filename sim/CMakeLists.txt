# rearrange_sim: Bullet physics (double precision) of tabletop episodes and the plan executor.
find_package(PkgConfig REQUIRED)
# bullet-float64 adds -DBT_USE_DOUBLE_PRECISION; it is PUBLIC so every file that includes Bullet
# through our headers agrees on btScalar
pkg_check_modules(bullet REQUIRED IMPORTED_TARGET bullet-float64)

add_library(rearrange_sim
  src/world.cpp
  src/trajectory.cpp
  src/base_path.cpp
  src/episode_core.cpp
  src/failure.cpp
  src/fault.cpp
  src/executor.cpp
  src/motion.cpp
  src/lattice_tool.cpp
  src/lattice_executor.cpp
  src/perturbation.cpp
  src/rollout.cpp
  src/replan.cpp
  src/closed_loop.cpp
)
add_library(rearrange::sim ALIAS rearrange_sim)
target_include_directories(rearrange_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:include>)
target_link_libraries(rearrange_sim PUBLIC rearrange::robots rearrange::planner PRIVATE PkgConfig::bullet)
# our headers do not include Bullet, but anything that does must agree on btScalar
target_compile_definitions(rearrange_sim PUBLIC BT_USE_DOUBLE_PRECISION)
target_compile_features(rearrange_sim PUBLIC cxx_std_17)
