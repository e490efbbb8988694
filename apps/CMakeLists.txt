find_package(CLI11 2 REQUIRED)
file(GLOB SHIPSTAB_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(shipstab ${SHIPSTAB_APP_SOURCES})
target_link_libraries(shipstab PRIVATE shipstab::model shipstab::analysis shipstab::plots
                                       CLI11::CLI11 fmt::fmt
                                       nlohmann_json::nlohmann_json)
# `shipstab vessels` lists the source tree's data/vessels, else the installed copy.
target_compile_definitions(shipstab PRIVATE
  SHIPSTAB_DATA_DIR="${PROJECT_SOURCE_DIR}/data/vessels"
  SHIPSTAB_INSTALL_DATA_DIR="${CMAKE_INSTALL_FULL_DATADIR}/shipstab/vessels")
shipstab_project_options(shipstab)
install(TARGETS shipstab RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
