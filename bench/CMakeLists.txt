find_package(benchmark REQUIRED)
find_package(Threads REQUIRED)
file(GLOB SHIPSTAB_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(shipstab-bench ${SHIPSTAB_BENCH_SOURCES})
target_link_libraries(shipstab-bench PRIVATE shipstab::analysis benchmark::benchmark
                                             Threads::Threads fmt::fmt)
target_compile_definitions(shipstab-bench PRIVATE SHIPSTAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
shipstab_project_options(shipstab-bench)
