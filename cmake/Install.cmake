# install(): libraries, headers, built-in targets, the executable and a passplanConfig.cmake
# so that a consumer writes find_package(passplan) and links passplan::runtime.
include(CMakePackageConfigHelpers)

install(TARGETS passplan_support passplan_grammar passplan_compiler passplan_runtime passplan
  EXPORT passplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

foreach(folder support grammar compiler runtime)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/passplan/${folder}
    FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/passplan.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/passplan)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/compiler/targets/
  DESTINATION ${CMAKE_INSTALL_DATADIR}/passplan/targets FILES_MATCHING PATTERN "*.json")

install(EXPORT passplanTargets NAMESPACE passplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/passplan)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/passplanConfig.cmake.in
  ${PROJECT_BINARY_DIR}/passplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/passplan)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/passplanConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/passplanConfig.cmake ${PROJECT_BINARY_DIR}/passplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/passplan)
