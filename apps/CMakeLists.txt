add_subdirectory(simulate)
add_subdirectory(estimate)
add_subdirectory(cylinder_corner_sim)
add_subdirectory(report)
