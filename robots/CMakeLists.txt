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
  src/rig.cpp
  src/stand_reach.cpp
  src/data_directory.cpp
)
add_library(rearrange::robots ALIAS rearrange_robots)
target_include_directories(rearrange_robots PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:include>)
target_link_libraries(rearrange_robots
  PUBLIC Eigen3::Eigen
  PRIVATE PkgConfig::urdfdom PkgConfig::assimp)
# The models are found at run time beside the executable (data_directory.h): the build tree's
# share/rearrange/robots is a link to the sources' models, the installed one a copy.
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/share/rearrange)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/models ${CMAKE_BINARY_DIR}/share/rearrange/robots SYMBOLIC)
target_compile_features(rearrange_robots PUBLIC cxx_std_17)
