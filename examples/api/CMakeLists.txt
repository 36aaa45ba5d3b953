# The API example: built with the project (add_subdirectory) or on its own against an
# installed passplan:
#   cmake -S examples/api -B build-example -DCMAKE_PREFIX_PATH=/where/passplan/is/installed
cmake_minimum_required(VERSION 3.20)
project(passplan_api_example LANGUAGES CXX)

if(NOT TARGET passplan::api)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  find_package(passplan 0.1 REQUIRED)
endif()

add_executable(passplan_api_example main.cpp)
target_link_libraries(passplan_api_example PRIVATE passplan::api)
if(COMMAND passplan_warnings)
  passplan_warnings(passplan_api_example)
endif()

# Inside the project's build the example is a test: it exits non-zero on a wrong pixel.
if(PASSPLAN_BUILD_TESTS)
  add_test(NAME api_example COMMAND passplan_api_example)
  set_tests_properties(api_example PROPERTIES LABELS examples)
endif()
