# `cmake --install BUILD --prefix P`: headers, static libraries, the rearrange program, the
# robot models (share/rearrange/robots) and a CMake package, so that
#   find_package(rearrange CONFIG REQUIRED)
# gives rearrange::planner, rearrange::bench, rearrange::robots, rearrange::sim and rearrange::render with their
# dependencies found again on the consumer's machine. Nothing in P names the source or build
# tree: data is found at run time (robots/data_directory.h), so P may be moved.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(REARRANGE_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/rearrange)
set_target_properties(rearrange_planner PROPERTIES EXPORT_NAME planner)
set_target_properties(rearrange_robots PROPERTIES EXPORT_NAME robots)
set_target_properties(rearrange_sim PROPERTIES EXPORT_NAME sim)
set_target_properties(rearrange_render PROPERTIES EXPORT_NAME render)
set_target_properties(rearrange_bench PROPERTIES EXPORT_NAME bench)

install(TARGETS rearrange_planner rearrange_bench rearrange_robots rearrange_sim rearrange_render
        EXPORT rearrangeTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS rearrange RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(dir planner/include experiment/include robots/include sim/include sim/render/include)
  install(DIRECTORY ${CMAKE_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(DIRECTORY ${CMAKE_SOURCE_DIR}/robots/models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/rearrange/robots)
install(FILES ${CMAKE_SOURCE_DIR}/LICENSE ${CMAKE_SOURCE_DIR}/CITATION.cff
        DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/rearrange)

install(EXPORT rearrangeTargets NAMESPACE rearrange:: DESTINATION ${REARRANGE_CMAKE_DIR})
configure_package_config_file(${CMAKE_SOURCE_DIR}/cmake/rearrangeConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cmake/rearrangeConfig.cmake
                              INSTALL_DESTINATION ${REARRANGE_CMAKE_DIR}
                              PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/rearrangeConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/rearrangeConfig.cmake
              ${CMAKE_BINARY_DIR}/cmake/rearrangeConfigVersion.cmake
              ${CMAKE_SOURCE_DIR}/cmake/rearrange_data_hook.cpp
        DESTINATION ${REARRANGE_CMAKE_DIR})
