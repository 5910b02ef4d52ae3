# The peg-in-hole contact models, one plugin library each.
foreach(model c1_tangent c1_fixed c2_tangent c2_fixed c3_tangent c3_fixed c4_exact)
  contactid_add_plugin(NAME ${model} SOURCES ${model}.cpp)
endforeach()
