contactid_test(NAME test_solve SOURCES solve_test.cpp LIBRARIES contactid_core)
