find_package(CLI11 2 REQUIRED)
file(GLOB SHIPSTAB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(shipstab ${SHIPSTAB_APP_SOURCES})
target_link_libraries(shipstab PRIVATE shipstab::model shipstab::analysis shipstab::plots
                                       CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
shipstab_project_options(shipstab)
install(TARGETS shipstab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
