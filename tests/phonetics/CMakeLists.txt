fala_test(phonetics DEPS fala_phonetics)

# libFuzzer target for the TextGrid reader, built with Debian's clang++ (the
# main build uses g++): core and phonetics sources compiled again with
# -fsanitize=fuzzer,address,undefined, then run for 20 s by a test.
find_program(FALA_CLANGXX NAMES clang++ clang++-14)
set(_fuzzer ${CMAKE_CURRENT_BINARY_DIR}/textgrid_fuzzer)
if(FALA_CLANGXX)
  file(GLOB _fuzz_src CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/src/*.cpp
                                        ${CMAKE_SOURCE_DIR}/player/phonetics/src/*.cpp)
  list(APPEND _fuzz_src ${CMAKE_SOURCE_DIR}/fuzz/textgrid_fuzzer.cpp)
  file(GLOB _fuzz_hdr CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/include/fala/core/*.h
                                        ${CMAKE_SOURCE_DIR}/player/phonetics/include/fala/phonetics/*.h
                                        ${CMAKE_SOURCE_DIR}/player/phonetics/src/*.h)
  add_custom_command(
    OUTPUT ${_fuzzer}
    COMMAND ${FALA_CLANGXX} -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -O1 -g -std=c++20
            -I${CMAKE_SOURCE_DIR}/core/include -I${CMAKE_SOURCE_DIR}/player/phonetics/include
            -I${CMAKE_SOURCE_DIR}/player/phonetics/src -I${CMAKE_BINARY_DIR}/generated
            "-DFALA_SOURCE_DATA_DIR=\"${FALA_SOURCE_DATA_DIR}\""
            "-DFALA_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_PREFIX}/share/fala\""
            ${_fuzz_src} -lcrypto -o ${_fuzzer}
    DEPENDS ${_fuzz_src} ${_fuzz_hdr} fala_version_header
    COMMENT "Building textgrid_fuzzer with clang (libFuzzer + ASan + UBSan)"
    VERBATIM)
  add_custom_target(textgrid_fuzzer ALL DEPENDS ${_fuzzer})
  add_test(NAME PhoneticsFuzz.TextGridReader
           COMMAND ${CMAKE_COMMAND} -DFUZZER=${_fuzzer}
                   -DSEEDS=${CMAKE_SOURCE_DIR}/tests/fixtures/transcriptions
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fuzz-textgrid -DSECONDS=20
                   -P ${CMAKE_SOURCE_DIR}/fuzz/run_fuzzer.cmake)
  set_tests_properties(PhoneticsFuzz.TextGridReader PROPERTIES LABELS "phonetics;fuzz" TIMEOUT 300)
else()
  message(STATUS "clang++ not found: the TextGrid fuzzer is not built (scripts/install-deps.sh installs clang)")
  # Fails with that message (run_fuzzer.cmake without FUZZER).
  add_test(NAME PhoneticsFuzz.TextGridReader COMMAND ${CMAKE_COMMAND} -P ${CMAKE_SOURCE_DIR}/fuzz/run_fuzzer.cmake)
  set_tests_properties(PhoneticsFuzz.TextGridReader PROPERTIES LABELS "phonetics;fuzz")
endif()
