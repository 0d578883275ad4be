# magnav_warnings(target): the project's warning set, applied per target so that
# third-party headers included as SYSTEM stay quiet.
function(magnav_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  # GCC 12 reports chained std::string operator+ as an overlapping memcpy (GCC bug 105329).
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(MAGNAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
