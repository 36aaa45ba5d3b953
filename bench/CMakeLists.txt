# Google Benchmark programs: every bench/*_bench.cpp is one program, bin/<name>.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE passplan_scene passplan_runtime passplan_compiler passplan_grammar benchmark::benchmark)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE PASSPLAN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  passplan_warnings(${name})
endforeach()

# pipeline_bench compares the executor with pixman; only it links pixman.
if(TARGET pipeline_bench)
  pkg_check_modules(pixman REQUIRED IMPORTED_TARGET pixman-1)
  target_link_libraries(pipeline_bench PRIVATE PkgConfig::pixman)
endif()
