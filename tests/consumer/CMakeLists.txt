# A downstream project that uses an installed shipstab through find_package (DESIGN.md item 12).
cmake_minimum_required(VERSION 3.22)
project(shipstab_consumer LANGUAGES CXX)
find_package(shipstab REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE shipstab::analysis)
