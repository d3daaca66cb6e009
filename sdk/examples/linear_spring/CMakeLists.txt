# An out-of-tree foundation law, built against an installed trackdyn:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/trackdyn/prefix && cmake --build build
#   TRACKDYN_PLUGIN_PATH=$PWD/build trackdyn plugins describe linear_spring
cmake_minimum_required(VERSION 3.20)
project(linear_spring LANGUAGES CXX)
find_package(trackdyn 0.1 REQUIRED)
trackdyn_add_foundation_plugin(linear_spring SOURCES linear_spring.cpp)
