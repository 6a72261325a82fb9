# Lattice family tests.
