# The layers are enforced by the build (core/CMakeLists.txt): a probe source compiled with a core
# module's own include root and flags (tests/CMakeLists.txt, trackdyn_layer_probe) must compile
# when it includes a header of a module the module declares, and must fail, with the compiler's
# "no such file" on that header, when it includes a header of a module it does not declare.
#   cmake -DBUILD_DIR=... -DMODULE=... -DALLOWED=header -DFORBIDDEN=header -DPROBE_DIR=... -P probe.cmake
foreach(v BUILD_DIR MODULE ALLOWED FORBIDDEN PROBE_DIR)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "probe.cmake: -D${v}=... is missing")
  endif()
endforeach()

# Each case compiles afresh: touch its source so the build tool does not answer from an earlier run.
function(probe kind header expect_success)
  set(target trackdyn_layer_probe_${MODULE}_${kind})
  file(TOUCH ${PROBE_DIR}/${target}.cpp)
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${BUILD_DIR} --target ${target}
                  RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(expect_success AND NOT status EQUAL 0)
    message(FATAL_ERROR "module ${MODULE}: #include \"${header}\" (a module it declares) does not compile:\n${out}")
  endif()
  if(NOT expect_success)
    if(status EQUAL 0)
      message(FATAL_ERROR "module ${MODULE}: #include \"${header}\" (a module it does not declare) compiled: "
                          "the layers are not enforced")
    endif()
    # GCC: "fatal error: engine/simulation.hpp: No such file or directory";
    # clang: "fatal error: 'engine/simulation.hpp' file not found".
    string(REPLACE "." "\\." rx "${header}")
    if(NOT out MATCHES "${rx}'?:? ?(No such file or directory|file not found)")
      message(FATAL_ERROR "module ${MODULE}: the probe including \"${header}\" failed, but not because "
                          "the header is out of reach:\n${out}")
    endif()
  endif()
  message(STATUS "module ${MODULE}: #include \"${header}\" ${kind}: as expected")
endfunction()

probe(allowed "${ALLOWED}" TRUE)
probe(forbidden "${FORBIDDEN}" FALSE)
