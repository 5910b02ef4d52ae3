contactid_test(NAME test_fit
  SOURCES test_circle_exact.cpp test_circle_degenerate.cpp test_circle_monte_carlo.cpp
  LIBRARIES contactid_core)
