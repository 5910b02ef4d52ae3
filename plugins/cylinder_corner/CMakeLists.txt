# The cylinder-on-a-box task (examples/cylinder_corner): its contact models
# and the motion constraint of a cylinder sliding across an edge. The corner
# contact uses the shared motion constraint pivot_on_edge (plugins/motion).
foreach(plugin cylinder_on_corner cylinder_on_edge slide_along_edge)
  contactid_add_plugin(NAME ${plugin} SOURCES ${plugin}.cpp)
endforeach()
