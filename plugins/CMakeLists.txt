add_subdirectory(peg_in_hole)
add_subdirectory(motion)
