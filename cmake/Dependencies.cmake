# Every dependency is a Debian package (scripts/bootstrap installs them).
find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(hwy REQUIRED) # Highway: the SIMD kernels' dynamic dispatch (runtime/lane_kernels.cpp)
find_package(PkgConfig REQUIRED)

# OpenImageIO 2.4's CMake config lists include directories that Debian does not ship
# (/usr/include/opencv4); its pkg-config file is clean, so use that.
# The libraries are linked by full path so that the exported targets need no pkg-config.
pkg_check_modules(OpenImageIO REQUIRED OpenImageIO)
add_library(passplan_oiio INTERFACE)
target_include_directories(passplan_oiio SYSTEM INTERFACE $<BUILD_INTERFACE:${OpenImageIO_INCLUDE_DIRS}>)
target_link_libraries(passplan_oiio INTERFACE ${OpenImageIO_LINK_LIBRARIES})
install(TARGETS passplan_oiio EXPORT passplanTargets)

# A real GL ES 1.1 through EGL (gl/): libegl-dev and libgles-dev, with Mesa's drivers at run time.
pkg_check_modules(PassplanEGL REQUIRED IMPORTED_TARGET egl glesv1_cm)

if(PASSPLAN_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(PASSPLAN_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()
