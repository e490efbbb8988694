# libFuzzer targets (clang only; configured by `cmake --preset fuzz`, run by tests/fuzz/run.sh).
# The model sources are compiled into each fuzz target's object library with
# -fsanitize=fuzzer-no-link,address,undefined so that coverage and sanitizers reach the loader and
# the --set parser; the shared model target (shipstab_model) is left untouched.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SHIPSTAB_FUZZ needs clang (libFuzzer); use `cmake --preset fuzz`")
endif()

set(SHIPSTAB_FUZZ_SANITIZERS -fsanitize=address,undefined -fno-sanitize-recover=undefined
                             -fno-omit-frame-pointer -g)
set(SHIPSTAB_LIB_DIR ${PROJECT_SOURCE_DIR}/lib)
# The model library's own source list (one list: a new lib source is fuzzed too).
get_target_property(SHIPSTAB_FUZZ_SOURCES shipstab_model SOURCES)
list(TRANSFORM SHIPSTAB_FUZZ_SOURCES PREPEND ${SHIPSTAB_LIB_DIR}/)
add_library(shipstab_fuzz_model OBJECT ${SHIPSTAB_FUZZ_SOURCES})
target_include_directories(shipstab_fuzz_model PUBLIC ${SHIPSTAB_LIB_DIR}/include)
target_link_libraries(shipstab_fuzz_model PUBLIC Eigen3::Eigen Boost::headers fmt::fmt
                                                 tomlplusplus::tomlplusplus)
target_compile_options(shipstab_fuzz_model PRIVATE -fsanitize=fuzzer-no-link
                                                   ${SHIPSTAB_FUZZ_SANITIZERS})

foreach(name fuzz_vessel_loader fuzz_set_override)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE shipstab_fuzz_model)  # links its objects too
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer ${SHIPSTAB_FUZZ_SANITIZERS}
                                         -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                         -Wno-sign-conversion -Werror)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer ${SHIPSTAB_FUZZ_SANITIZERS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endforeach()
