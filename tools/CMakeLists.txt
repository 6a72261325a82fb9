add_subdirectory(rearrange)
