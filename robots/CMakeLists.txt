# rearrange_robots: robot models (URDF via urdfdom, meshes via assimp), kinematics and IK (Eigen).
# No physics here: sim/ builds Bullet bodies from these models.
find_package(PkgConfig REQUIRED)
pkg_check_modules(urdfdom REQUIRED IMPORTED_TARGET urdfdom)
pkg_check_modules(assimp REQUIRED IMPORTED_TARGET assimp)

add_library(rearrange_robots
  src/model.cpp
  src/urdf.cpp
  src/mesh.cpp
  src/ik.cpp
  src/presets.cpp
)
add_library(rearrange::robots ALIAS rearrange_robots)
target_include_directories(rearrange_robots PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(rearrange_robots
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::urdfdom PkgConfig::assimp)
target_compile_definitions(rearrange_robots PRIVATE
  REARRANGE_ROBOT_MODELS="${CMAKE_CURRENT_SOURCE_DIR}/models")
target_compile_features(rearrange_robots PUBLIC cxx_std_17)
