# One GoogleTest program per library folder: tests/<folder>/*_test.cpp, each file testing the
# library file of the same name. tests/common/ holds helpers shared by all of them.
include(GoogleTest)

file(GLOB common_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.cpp)
add_library(passplan_test_common STATIC ${common_sources})
target_include_directories(passplan_test_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(passplan_test_common PUBLIC passplan_support GTest::gtest GTest::gmock)
target_compile_definitions(passplan_test_common PUBLIC
  PASSPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  PASSPLAN_BINARY_DIR="${PROJECT_BINARY_DIR}"
  PASSPLAN_EXECUTABLE="$<TARGET_FILE:passplan>")
passplan_warnings(passplan_test_common)

# Each program links only the library it tests, so one library can be built and tested alone.
set(library_of_support passplan_support)
set(library_of_grammar passplan_grammar)
set(library_of_compiler passplan_compiler)
set(library_of_runtime passplan_runtime)
set(library_of_raster passplan_raster)
set(library_of_scene passplan_scene)
set(library_of_api passplan_api)
set(library_of_analysis passplan_analysis)
set(library_of_gl passplan_gl)
set(library_of_gl_softpipe passplan_gl)
set(library_of_cli passplan_scene)
foreach(folder support grammar compiler runtime raster scene api analysis gl gl_softpipe cli)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(${folder}_tests ${sources})
  target_link_libraries(${folder}_tests PRIVATE passplan_test_common ${library_of_${folder}} GTest::gtest_main)
  passplan_warnings(${folder}_tests)
  if(PASSPLAN_SANITIZE)
    # Property tests draw fewer cases under the sanitizers (10× slower): there they look for
    # memory and undefined-behaviour errors on the same paths; the counts are the normal build's.
    target_compile_definitions(${folder}_tests PRIVATE PASSPLAN_SANITIZED_TESTS=1)
  endif()
  set(environment "")
  if(folder MATCHES "^gl")
    # The GL programs keep Mesa's driver loaded to the end, with its threads; LeakSanitizer's
    # exit-time scan of them crashes now and then ("Tracer caught signal 11"), so it is off
    # there. Every other program keeps it.
    set(environment "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  endif()
  gtest_discover_tests(${folder}_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS ${folder} ENVIRONMENT "${environment}")
endforeach()
# The command-line tests run bin/passplan.
if(TARGET cli_tests)
  add_dependencies(cli_tests passplan)
endif()

# find_package(passplan) works for a consumer: install into a scratch prefix, then configure,
# build and run examples/consumer against it.
add_test(NAME consumer_builds_against_installed_tree
  COMMAND ${CMAKE_COMMAND}
    -DBINARY_DIR=${PROJECT_BINARY_DIR}
    -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DGENERATOR=${CMAKE_GENERATOR}
    -DSANITIZE=${PASSPLAN_SANITIZE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.cmake)
set_tests_properties(consumer_builds_against_installed_tree PROPERTIES LABELS install TIMEOUT 600)

# The fuzz targets' checks replaying every saved finding (label fuzz); with PASSPLAN_FUZZ,
# the libFuzzer targets themselves.
add_subdirectory(fuzz)
