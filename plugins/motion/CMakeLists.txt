# The anticipated-motion constraints of the paper's section 4.2.
foreach(motion fixed_in_object pivot_on_edge slide_along_axis)
  contactid_add_plugin(NAME ${motion} SOURCES ${motion}.cpp)
endforeach()
