# Runs a libFuzzer binary briefly on a fresh copy of its seed corpus (the
# fuzzer adds inputs to the corpus folder, so the fixtures are never touched).
#   cmake -DFUZZER=<binary> -DSEEDS=<folder> -DWORK=<folder> [-DSECONDS=20] -P run_fuzzer.cmake
if(NOT FUZZER)
  message(FATAL_ERROR "no fuzzer given: fuzz/CMakeLists.txt builds them when clang++ with libFuzzer is "
                      "present (scripts/install-deps.sh installs clang and libclang-rt-14-dev)")
endif()
if(NOT EXISTS ${FUZZER})
  message(FATAL_ERROR "${FUZZER} is not built: cmake --build build --target fala_fuzzers")
endif()
if(NOT SECONDS)
  set(SECONDS 20)
endif()
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK}/corpus ${WORK}/artifacts)
file(GLOB _seeds ${SEEDS}/*)
foreach(_s IN LISTS _seeds)
  if(NOT IS_DIRECTORY ${_s})
    file(COPY ${_s} DESTINATION ${WORK}/corpus)
  endif()
endforeach()
execute_process(
  COMMAND ${FUZZER} -max_total_time=${SECONDS} -seed=1 -rss_limit_mb=2048 -timeout=10
          -artifact_prefix=${WORK}/artifacts/ ${WORK}/corpus
  RESULT_VARIABLE _rc)
file(GLOB _crashes ${WORK}/artifacts/*)
if(NOT _rc EQUAL 0 OR _crashes)
  message(FATAL_ERROR "fuzzer ${FUZZER} failed (exit ${_rc}); inputs that failed: ${_crashes}")
endif()
message(STATUS "fuzzer ran ${SECONDS} s with no crash")
