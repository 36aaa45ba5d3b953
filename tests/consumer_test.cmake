# Installs the build into a scratch prefix, checks the installed include layout, builds
# examples/consumer against it, and compiles every installed stage header.
set(prefix ${BINARY_DIR}/consumer-test/prefix)
set(build ${BINARY_DIR}/consumer-test/build)
set(stages ${BINARY_DIR}/consumer-test/stages)
file(REMOVE_RECURSE ${BINARY_DIR}/consumer-test)

function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE result)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "failed (${result}): ${ARGV}")
  endif()
endfunction()

function(expect_entries folder expected)
  file(GLOB entries RELATIVE ${folder} ${folder}/*)
  list(SORT entries)
  if(NOT "${entries}" STREQUAL "${expected}")
    message(FATAL_ERROR "${folder} holds '${entries}', expected '${expected}'")
  endif()
endfunction()

set(flags "")
if(SANITIZE)
  set(flags "-fsanitize=address,undefined")
endif()
run(${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${prefix})

# The public headers at the top, the stage headers under detail/, nothing else.
set(include ${prefix}/include/passplan)
expect_entries(${include} "detail;diagnostic.hpp;passplan.hpp;session.hpp")
expect_entries(${include}/detail "compiler;grammar;raster;runtime;scene;support")

run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/examples/consumer -B ${build} -G ${GENERATOR}
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_FLAGS=${flags} -DCMAKE_EXE_LINKER_FLAGS=${flags})
run(${CMAKE_COMMAND} --build ${build})
run(${build}/consumer)

# Every installed stage header compiles from the installed tree alone, together with the
# public headers (one InputError, whichever way it is reached).
file(GLOB_RECURSE stage_headers RELATIVE ${include} ${include}/detail/*.hpp)
list(SORT stage_headers)
set(source "#include <passplan/passplan.hpp>\n")
foreach(header ${stage_headers})
  string(APPEND source "#include <passplan/${header}>\n")
endforeach()
string(APPEND source "static_assert(sizeof(passplan::InputError) > 0);\n")
file(WRITE ${stages}/source/stages.cpp "${source}")
file(WRITE ${stages}/source/CMakeLists.txt "cmake_minimum_required(VERSION 3.20)
project(passplan_stage_headers LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(passplan 0.1 REQUIRED)
add_library(stage_headers OBJECT stages.cpp)
target_link_libraries(stage_headers PRIVATE passplan::api passplan::scene passplan::raster passplan::runtime
  passplan::compiler passplan::grammar passplan::support Boost::headers)
")
run(${CMAKE_COMMAND} -S ${stages}/source -B ${stages}/build -G ${GENERATOR} -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${stages}/build)
