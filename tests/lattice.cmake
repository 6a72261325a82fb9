# Lattice family tests.
rearrange_add_test(lattice_core_test lattice_core_test.cpp)
rearrange_add_test(lattice_planner_test lattice_planner_test.cpp)
rearrange_add_test(lattice_cli_test lattice_cli_test.cpp)
