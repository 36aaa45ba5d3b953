# install(): libraries, headers, built-in targets, the executable and a passplanConfig.cmake
# so that a consumer writes find_package(passplan) and links passplan::api.
include(CMakePackageConfigHelpers)

# The libraries a program may link: passplan::api, and the stage libraries beneath it. The
# analysis library is the command line's own and is not installed.
install(TARGETS passplan_support passplan_grammar passplan_compiler passplan_runtime passplan_raster passplan_scene passplan_api passplan
  EXPORT passplanTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The public headers, the stable interface (docs/api.md), at the top of include/passplan/.
set(public_include ${CMAKE_INSTALL_INCLUDEDIR}/passplan)
install(FILES ${PROJECT_SOURCE_DIR}/api/passplan.hpp ${PROJECT_SOURCE_DIR}/api/session.hpp
  ${PROJECT_SOURCE_DIR}/api/frame_queue.hpp
  ${PROJECT_BINARY_DIR}/include/passplan/version.hpp DESTINATION ${public_include})
install(FILES ${PROJECT_SOURCE_DIR}/support/diagnostic.hpp DESTINATION ${public_include})

# The stage headers, which may change in any version, under include/passplan/detail/: each
# stage library's folder. The stage headers reach InputError as "support/diagnostic.hpp",
# which there forwards to the public header, so that one file defines it.
foreach(folder support grammar compiler runtime raster scene)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/
    DESTINATION ${public_include}/detail/${folder}
    FILES_MATCHING PATTERN "*.hpp" PATTERN "diagnostic.hpp" EXCLUDE)
endforeach()
file(CONFIGURE OUTPUT ${PROJECT_BINARY_DIR}/install/detail/support/diagnostic.hpp
  CONTENT "#pragma once\n// Installed by cmake/Install.cmake: InputError and diagnostics are public headers.\n#include <passplan/diagnostic.hpp>\n")
install(FILES ${PROJECT_BINARY_DIR}/install/detail/support/diagnostic.hpp DESTINATION ${public_include}/detail/support)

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
