# Install rules for the C++ package: headers, the shared core library, and a CMake package config so
# that robot software can `find_package(hybridtrav)` and link `hybridtrav::core`.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(HYBRIDTRAV_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hybridtrav)

install(TARGETS hybridtrav_core EXPORT hybridtravTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/cpp/hybridtrav/include/hybridtrav
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT hybridtravTargets NAMESPACE hybridtrav:: DESTINATION ${HYBRIDTRAV_CMAKE_DIR})

configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hybridtravConfig.cmake.in
  ${PROJECT_BINARY_DIR}/hybridtravConfig.cmake INSTALL_DESTINATION ${HYBRIDTRAV_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hybridtravConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hybridtravConfig.cmake ${PROJECT_BINARY_DIR}/hybridtravConfigVersion.cmake
  DESTINATION ${HYBRIDTRAV_CMAKE_DIR})
