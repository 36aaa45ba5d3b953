cmake_minimum_required(VERSION 3.20)
project(passplan VERSION 0.1.0 LANGUAGES C CXX)

# passplan: compile shading expressions into fixed-function passes, run them on an
# exact 8-bit fragment pipeline and report what the limited precision cost.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

option(PASSPLAN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(PASSPLAN_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(PASSPLAN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)
include(cmake/Warnings.cmake)

if(PASSPLAN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# Each library is every .cpp of its folder; headers sit beside them and are included
# relative to the project root ("grammar/ast.hpp").
function(passplan_library name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    # A library whose folder holds only headers so far still links as a library.
    set(sources ${PROJECT_BINARY_DIR}/empty_${name}.cpp)
    file(WRITE ${sources} "")
  endif()
  add_library(passplan_${name} STATIC ${sources})
  add_library(passplan::${name} ALIAS passplan_${name})
  set_target_properties(passplan_${name} PROPERTIES
    EXPORT_NAME ${name} OUTPUT_NAME passplan_${name} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(passplan_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/passplan>)
  passplan_warnings(passplan_${name})
endfunction()

passplan_library(support support)
target_link_libraries(passplan_support PUBLIC fmt::fmt nlohmann_json::nlohmann_json)

passplan_library(grammar grammar)
target_link_libraries(passplan_grammar PUBLIC passplan_support PRIVATE Boost::headers)

passplan_library(compiler compiler)
target_link_libraries(passplan_compiler PUBLIC passplan_grammar passplan_support nlohmann_json::nlohmann_json)
target_compile_definitions(passplan_compiler PRIVATE
  PASSPLAN_TARGETS_DIR="${PROJECT_SOURCE_DIR}/compiler/targets"
  PASSPLAN_INSTALLED_TARGETS_DIR="${CMAKE_INSTALL_FULL_DATADIR}/passplan/targets")

passplan_library(runtime runtime)
target_link_libraries(passplan_runtime PUBLIC passplan_compiler passplan_support PRIVATE passplan_oiio)

file(GLOB cli_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.cpp)
add_executable(passplan ${cli_sources})
target_link_libraries(passplan PRIVATE passplan_runtime passplan_compiler passplan_grammar CLI11::CLI11)
target_include_directories(passplan PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(passplan PRIVATE PASSPLAN_VERSION="${PROJECT_VERSION}")
passplan_warnings(passplan)

include(cmake/Install.cmake)

if(PASSPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(PASSPLAN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
