# Warnings apply to orthodyn's own targets only (fmt's rule); dependencies come in as imported targets,
# whose headers are system headers and stay quiet.
function(orthodyn_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow)
    if(ORTHODYN_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()
