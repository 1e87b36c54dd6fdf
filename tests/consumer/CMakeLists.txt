# A tiny project that uses an installed cagebench through find_package.
cmake_minimum_required(VERSION 3.20)
project(cagebench_consumer CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(cagebench REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE cagebench::core cagebench::sim)
