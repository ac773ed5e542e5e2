# `cmake --install` puts the library, its headers and a CandelaConfig.cmake in place so that
# find_package(Candela CONFIG) + target_link_libraries(app PRIVATE Candela::candela) works
# (Candela::candela_app adds the registry of methods, app/methods.h).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS candela candela_dist candela_app EXPORT CandelaTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/src/candela DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.h" PATTERN "*_test.*" EXCLUDE)
if(TARGET candela_cli)
  install(TARGETS candela_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
install(EXPORT CandelaTargets NAMESPACE Candela:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Candela)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/CandelaConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/CandelaConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Candela)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/CandelaConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/CandelaConfig.cmake ${PROJECT_BINARY_DIR}/CandelaConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Candela)
