# The smallest program that uses an installed passplan through find_package.
cmake_minimum_required(VERSION 3.20)
project(passplan_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(passplan 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE passplan::api)
