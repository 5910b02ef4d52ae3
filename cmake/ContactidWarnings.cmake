# One place for the warning policy: -Wall -Wextra -Wpedantic, clean, on every
# target of ours. GCC 12 reports -Wrestrict inside libstdc++'s std::string
# operator+ at -O2 (GCC bug 105329/105651, a false positive fixed in GCC 13);
# it is silenced there only, so that real warnings stay visible.
function(contactid_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
endfunction()
