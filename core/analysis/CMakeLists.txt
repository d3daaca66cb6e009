# Signal analysis sources; the core CMake adds them to the core library (which links Eigen3::Eigen).
set(TRACKDYN_ANALYSIS_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/signal.cpp PARENT_SCOPE)
