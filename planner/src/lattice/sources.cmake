# Lattice family: pick-n-swaps with k buffers.
set(REARRANGE_LATTICE_SOURCES
)
