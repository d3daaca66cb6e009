# my_law: a foundation-law plugin for trackdyn, built out of tree against an installed trackdyn.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/trackdyn/prefix && cmake --build build
#   export TRACKDYN_PLUGIN_PATH=$PWD/build
#   trackdyn plugins describe my_law      # equations and parameters
#   trackdyn plugins check my_law         # the law contract suite
#   trackdyn lab lab.toml --out lab_out   # the virtual lab bench
#   trackdyn run scenario.toml --out run_out
cmake_minimum_required(VERSION 3.20)
project(my_law LANGUAGES CXX)
find_package(trackdyn 1.2 REQUIRED)  # the plugin ABI this law is written for (any trackdyn 1.x, x >= 2)
trackdyn_add_foundation_plugin(my_law SOURCES my_law.cpp)
