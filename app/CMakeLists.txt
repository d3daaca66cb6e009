add_executable(trackdyn main.cpp)
target_link_libraries(trackdyn PRIVATE trackdyn::core CLI11::CLI11)
install(TARGETS trackdyn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
