# magnav_warnings(target): the project's warning set, applied per target so that
# third-party headers included as SYSTEM stay quiet.
function(magnav_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(MAGNAV_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
