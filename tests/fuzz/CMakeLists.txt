# The fuzz targets' checks (fuzz_checks.cpp), shared by the libFuzzer targets
# (PASSPLAN_FUZZ=ON, clang) and by the regression test of the normal suite, which replays
# every saved finding in regressions/<target>/.
add_library(passplan_fuzz_checks STATIC fuzz_checks.cpp)
target_include_directories(passplan_fuzz_checks PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(passplan_fuzz_checks PUBLIC passplan_analysis passplan_scene passplan_compiler passplan_grammar)
passplan_warnings(passplan_fuzz_checks)

if(PASSPLAN_FUZZ)
  # One libFuzzer program per check: fuzz_parse, fuzz_compile, ... (scripts/fuzz runs them).
  add_custom_target(fuzz)
  foreach(check parse compile plan target scene render suite)
    add_executable(fuzz_${check} fuzz_target.cpp)
    target_compile_definitions(fuzz_${check} PRIVATE PASSPLAN_FUZZ_CHECK=passplan::fuzz::check_${check})
    target_link_libraries(fuzz_${check} PRIVATE passplan_fuzz_checks)
    target_link_options(fuzz_${check} PRIVATE -fsanitize=fuzzer)
    passplan_warnings(fuzz_${check})
    add_dependencies(fuzz fuzz_${check})
  endforeach()
endif()

if(PASSPLAN_BUILD_TESTS)
  add_executable(fuzz_tests regressions_test.cpp)
  target_link_libraries(fuzz_tests PRIVATE passplan_test_common passplan_fuzz_checks GTest::gtest_main)
  passplan_warnings(fuzz_tests)
  gtest_discover_tests(fuzz_tests DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} PROPERTIES LABELS fuzz)
endif()
