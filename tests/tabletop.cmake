# Tabletop family tests.
rearrange_add_test(tabletop_cost_test tabletop_cost_test.cpp)
rearrange_add_test(tabletop_validator_test tabletop_validator_test.cpp)
rearrange_add_test(tabletop_io_test tabletop_io_test.cpp)
rearrange_add_test(tabletop_stands_test tabletop_stands_test.cpp)
rearrange_add_test(tabletop_generator_test tabletop_generator_test.cpp)
rearrange_add_test(cli_test cli_test.cpp)
# Help generated from the command tree's declarations, for every subcommand (issue 13).
rearrange_add_test(cli_help_test cli_help_test.cpp)
target_link_libraries(cli_help_test PRIVATE rearrange_cli)
rearrange_add_test(tabletop_search_test tabletop_search_test.cpp)
rearrange_add_test(tabletop_conformance_test tabletop_conformance_test.cpp)
rearrange_add_test(tabletop_mobile_reach_test tabletop_mobile_reach_test.cpp)
if(REARRANGE_SANITIZE)
  target_compile_definitions(tabletop_conformance_test PRIVATE REARRANGE_SANITIZE_BUILD)
endif()
# Planners of one's own through the public registration calls (issue 13).
rearrange_add_test(custom_planner_test custom_planner_test.cpp)
rearrange_add_test(tabletop_trlb_test tabletop_trlb_test.cpp)
# white-box tests of TRLB's internal parts (planner/src/tabletop/*.h)
target_include_directories(tabletop_trlb_test PRIVATE ${CMAKE_SOURCE_DIR}/planner/src)
# ORLA* optimal within its model: the exact buffer allocation (planner/src/tabletop) and search
rearrange_add_test(tabletop_orla_test tabletop_orla_test.cpp)
target_include_directories(tabletop_orla_test PRIVATE ${CMAKE_SOURCE_DIR}/planner/src)
