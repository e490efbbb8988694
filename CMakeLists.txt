cmake_minimum_required(VERSION 3.22)
project(shipstab VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Linearization and stability analysis of 3-DOF ship maneuvering models")

# Options default on only when shipstab is the top-level project (as fmt and Sophus do).
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SHIPSTAB_TOP_LEVEL ON)
else()
  set(SHIPSTAB_TOP_LEVEL OFF)
endif()
option(SHIPSTAB_BUILD_APPS "Build the shipstab CLI" ${SHIPSTAB_TOP_LEVEL})
option(SHIPSTAB_BUILD_TESTS "Build the test suite" ${SHIPSTAB_TOP_LEVEL})
option(SHIPSTAB_BUILD_BENCH "Build the benchmarks" ${SHIPSTAB_TOP_LEVEL})
option(SHIPSTAB_WERROR "Treat warnings as errors in project code" ${SHIPSTAB_TOP_LEVEL})
option(SHIPSTAB_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SHIPSTAB_FUZZ "Build libFuzzer targets (needs clang)" OFF)
# The pybind11 module `import shipstab` (python/); off under the sanitizers (a dlopen'ed module
# and the ASan runtime do not mix).
option(SHIPSTAB_BUILD_PYTHON "Build the Python module (pybind11)" ${SHIPSTAB_TOP_LEVEL})

# ccache where it is installed (.ci/install-deps installs it): rebuilds of unchanged files are
# cache hits, across build folders too (CCACHE_BASEDIR, see the README's Development section).
find_program(SHIPSTAB_CCACHE ccache)
if(SHIPSTAB_TOP_LEVEL AND SHIPSTAB_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${SHIPSTAB_CCACHE})
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(ShipstabWarnings)
include(ShipstabEmbed)
include(GNUInstallDirs)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.71 REQUIRED)  # header-only: odeint, math
find_package(fmt REQUIRED)
find_package(NLopt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

add_subdirectory(lib)
add_subdirectory(analysis)
add_subdirectory(reporting)
add_subdirectory(plots)
if(SHIPSTAB_BUILD_APPS)
  add_subdirectory(apps)
endif()
if(SHIPSTAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SHIPSTAB_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(SHIPSTAB_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(SHIPSTAB_BUILD_PYTHON)
  add_subdirectory(python)
endif()

include(ShipstabInstall)
