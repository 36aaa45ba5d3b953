# The smallest program that uses an installed passplan through find_package. It links
# passplan::api alone, so it sees only the public headers at the top of include/passplan/.
cmake_minimum_required(VERSION 3.20)
project(passplan_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(passplan 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE passplan::api)
# The public headers compile cleanly under a consumer's strict warnings.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic -Werror)
endif()

# passplan::api puts no stage header on the include path: the stage headers are reached only
# by linking a stage library (passplan::compiler, passplan::runtime, ...).
get_target_property(api_includes passplan::api INTERFACE_INCLUDE_DIRECTORIES)
foreach(folder ${api_includes})
  if(EXISTS ${folder}/compiler OR EXISTS ${folder}/runtime OR folder MATCHES "/detail$")
    message(FATAL_ERROR "passplan::api's include path ${folder} holds stage headers")
  endif()
endforeach()
