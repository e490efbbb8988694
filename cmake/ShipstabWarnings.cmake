# shipstab_project_options(<target>): warnings (errors with SHIPSTAB_WERROR) and sanitizers
# for project code only. Third-party headers come in as SYSTEM includes via their targets.
function(shipstab_project_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion)
  if(SHIPSTAB_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SHIPSTAB_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined
                                             -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
    # GCC 12 reports false -Wmaybe-uninitialized inside libstdc++ (std::function, <regex>)
    # when instrumented; keep every other warning an error.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
  endif()
endfunction()
