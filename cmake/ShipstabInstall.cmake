include(CMakePackageConfigHelpers)

set(SHIPSTAB_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/shipstab)
install(TARGETS shipstab_model shipstab_analysis shipstab_report shipstab_plots
        EXPORT shipstabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY lib/include/ analysis/include/ reporting/include/ plots/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/shipstab)
install(EXPORT shipstabTargets NAMESPACE shipstab:: DESTINATION ${SHIPSTAB_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/shipstabConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/shipstabConfig.cmake
                              INSTALL_DESTINATION ${SHIPSTAB_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/shipstabConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/shipstabConfig.cmake
              ${PROJECT_BINARY_DIR}/shipstabConfigVersion.cmake
        DESTINATION ${SHIPSTAB_INSTALL_CMAKEDIR})
