# shipstab::report: the analyses of `shipstab report`, run on one vessel into one ReportData
# (report_data.h). plots/ turns it into the page, JSON, tables and figures.
file(GLOB SHIPSTAB_REPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(shipstab_report ${SHIPSTAB_REPORT_SOURCES})
add_library(shipstab::report ALIAS shipstab_report)
set_target_properties(shipstab_report PROPERTIES EXPORT_NAME report)
target_include_directories(shipstab_report PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(shipstab_report PUBLIC shipstab_analysis PRIVATE fmt::fmt
                                                                tomlplusplus::tomlplusplus)
# The study file of `report --uncertainty` is read with the vessel loaders' TOML helpers
# (lib/src/toml_util.h, compiled into shipstab::model).
target_include_directories(shipstab_report PRIVATE ${PROJECT_SOURCE_DIR}/lib/src)
shipstab_project_options(shipstab_report)
# The note's example scenario, one source of truth: the shipped file, without its vessel key
# (relative to the file's folder; the report uses its own vessel).
shipstab_embed_text(shipstab_report ${PROJECT_SOURCE_DIR}/data/scenarios/note_example.toml
                    shipstab/report/embedded/note_example_toml.h shipstab::report::embedded
                    kNoteExampleToml DROP_LINES_MATCHING "vessel[ \t]*=")
