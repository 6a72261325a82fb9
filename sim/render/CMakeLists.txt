# rearrange_render: off-screen OpenGL 3.3 core rendering (EGL surfaceless or OSMesa, chosen at
# run time), PNG and GIF evidence, and verification of arrangements from pixels. Never link libGL
# or libOpenGL here: GL entry points come from the context (see gl_context.h).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_package(PNG REQUIRED)
find_package(GIF REQUIRED)
find_package(Freetype REQUIRED)
find_package(ZLIB REQUIRED)

add_library(rearrange_render
  src/animation.cpp
  src/annotate.cpp
  src/camera.cpp
  src/canvas.cpp
  src/evidence.cpp
  src/egl_context.cpp
  src/encode_queue.cpp
  src/evidence_files.cpp
  src/evidence_index.cpp
  src/image.cpp
  src/image_limits.cpp
  src/lattice_evidence.cpp
  src/lattice_view.cpp
  src/image_check.cpp
  src/mesh.cpp
  src/osmesa_context.cpp
  src/palette.cpp
  src/pixel_observer.cpp
  src/renderer.cpp
  src/replay.cpp
  src/robot_view.cpp
  src/simulation_report.cpp
  src/tabletop_view.cpp
  src/text.cpp
  src/timelapse.cpp
)
add_library(rearrange::render ALIAS rearrange_render)
target_include_directories(rearrange_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                  $<INSTALL_INTERFACE:include>)
target_link_libraries(rearrange_render
  PUBLIC rearrange::planner rearrange::robots rearrange::sim Eigen3::Eigen
  PRIVATE PkgConfig::OSMESA PkgConfig::EGL Threads::Threads PNG::PNG GIF::GIF Freetype::Freetype ZLIB::ZLIB)
