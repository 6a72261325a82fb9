include(GoogleTest)

# rearrange_add_test(NAME SOURCES...): one GoogleTest binary, its tests discovered by CTest.
function(rearrange_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE rearrange::planner GTest::gtest GTest::gtest_main Threads::Threads)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    REARRANGE_SHARED_DATA="${REARRANGE_SHARED_DATA}"
    REARRANGE_SCENES="${REARRANGE_SCENES}"
    REARRANGE_CLI="$<TARGET_FILE:rearrange>")
  add_dependencies(${name} rearrange)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

include(${CMAKE_CURRENT_SOURCE_DIR}/tabletop.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/lattice.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/render.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/hardening.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/install.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/python.cmake)
