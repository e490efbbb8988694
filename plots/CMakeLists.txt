find_package(Boost 1.71 REQUIRED COMPONENTS iostreams filesystem system)
file(GLOB SHIPSTAB_PLOTS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(shipstab_plots ${SHIPSTAB_PLOTS_SOURCES})
add_library(shipstab::plots ALIAS shipstab_plots)
set_target_properties(shipstab_plots PROPERTIES EXPORT_NAME plots)
target_include_directories(shipstab_plots PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(shipstab_plots PUBLIC shipstab_report PRIVATE fmt::fmt Boost::iostreams
                                            Boost::filesystem Boost::system
                                            nlohmann_json::nlohmann_json)
shipstab_project_options(shipstab_plots)
target_compile_definitions(shipstab_plots PRIVATE SHIPSTAB_VERSION="${PROJECT_VERSION}")
# The page skeleton and CSS of index.html, compiled in (an installed shipstab reads no template).
shipstab_embed_text(shipstab_plots ${CMAKE_CURRENT_SOURCE_DIR}/templates/report.html
                    shipstab/plots/embedded/report_html.h shipstab::plots::embedded kReportHtml)
