# libFuzzer targets, one per reader of outside input (docs/fuzzing.md).
#
# The main build uses g++, which has no libFuzzer, so each target is built
# with Debian's clang++ by custom commands: the fala sources it needs are
# compiled again with -fsanitize=fuzzer-no-link,address,undefined (each source
# once, shared by the targets that need it) and linked with
# -fsanitize=fuzzer. All of them belong to the one target `fala_fuzzers`.
# With FALA_BUILD_TESTS each target also gets a ctest `fuzz.<name>` that runs
# it briefly on a copy of its seed corpus fuzz/corpus/<name>/ (run_fuzzer.cmake).
# Without a working clang++ nothing here is built and the tests are
# registered as disabled, with a message saying so.

set(FALA_FUZZ_SECONDS 15 CACHE STRING "Seconds each fuzzer runs in its ctest")

find_program(FALA_CLANGXX NAMES clang++ clang++-14)
set(_fuzz_bin ${CMAKE_CURRENT_BINARY_DIR})
if(FALA_CLANGXX AND NOT DEFINED FALA_FUZZ_WORKS)
  # clang++ without the libFuzzer runtime (libclang-rt-14-dev) cannot link a fuzzer.
  file(WRITE ${_fuzz_bin}/probe.cpp
       "#include <cstddef>\n#include <cstdint>\n"
       "extern \"C\" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n")
  execute_process(COMMAND ${FALA_CLANGXX} -fsanitize=fuzzer,address,undefined ${_fuzz_bin}/probe.cpp
                          -o ${_fuzz_bin}/probe
                  RESULT_VARIABLE _probe_rc OUTPUT_QUIET ERROR_QUIET)
  if(_probe_rc EQUAL 0)
    set(FALA_FUZZ_WORKS ON CACHE INTERNAL "clang++ links libFuzzer + ASan + UBSan programs")
  else()
    set(FALA_FUZZ_WORKS OFF CACHE INTERNAL "clang++ links libFuzzer + ASan + UBSan programs")
  endif()
endif()
if(NOT FALA_CLANGXX OR NOT FALA_FUZZ_WORKS)
  message(STATUS "Fuzzers NOT built: clang++ with libFuzzer is missing (scripts/install-deps.sh installs "
                 "clang and libclang-rt-14-dev); their fuzz.* tests are registered as disabled")
  set(_fuzz_enabled OFF)
else()
  set(_fuzz_enabled ON)
endif()

set(_fuzz_flags -std=c++20 -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined
                -fno-sanitize-recover=undefined)
set(_fuzz_includes -I${CMAKE_BINARY_DIR}/generated -I${CMAKE_CURRENT_SOURCE_DIR} -isystem /usr/include/stb)
file(GLOB _fuzz_include_dirs LIST_DIRECTORIES true ${CMAKE_SOURCE_DIR}/*/include ${CMAKE_SOURCE_DIR}/player/*/include)
foreach(_d IN LISTS _fuzz_include_dirs)
  list(APPEND _fuzz_includes -I${_d})
endforeach()
set(FALA_FUZZ_OBJECTS "")
set(FALA_FUZZ_BINARIES "")

# _fala_fuzz_object(<source> <out-var>): the instrumented object of a source,
# its compile command declared the first time a target asks for it.
function(_fala_fuzz_object src out)
  file(RELATIVE_PATH _rel ${CMAKE_SOURCE_DIR} ${src})
  set(_obj ${_fuzz_bin}/obj/${_rel}.o)
  if(NOT _obj IN_LIST FALA_FUZZ_OBJECTS)
    get_filename_component(_dir ${_obj} DIRECTORY)
    file(MAKE_DIRECTORY ${_dir})
    add_custom_command(
      OUTPUT ${_obj}
      COMMAND ${FALA_CLANGXX} ${_fuzz_flags} -fsanitize=fuzzer-no-link ${_fuzz_includes}
              "-DFALA_SOURCE_DATA_DIR=\"${FALA_SOURCE_DATA_DIR}\""
              "-DFALA_INSTALL_DATA_DIR=\"${CMAKE_INSTALL_PREFIX}/share/fala\""
              -MD -MF ${_obj}.d -c ${src} -o ${_obj}
      DEPENDS ${src}
      DEPFILE ${_obj}.d
      COMMENT "Compiling ${_rel} with clang (libFuzzer + ASan + UBSan)"
      VERBATIM)
    set(FALA_FUZZ_OBJECTS ${FALA_FUZZ_OBJECTS} ${_obj} PARENT_SCOPE)
  endif()
  set(${out} ${_obj} PARENT_SCOPE)
endfunction()

# fala_fuzzer(<name> SOURCES <fala sources...> [LIBS <link flags...>] [SEEDS <folder>])
# Builds fuzz/<name>_fuzzer.cpp with the fala sources it reaches into the
# binary <name>_fuzzer, and registers the ctest fuzz.<name> running it
# FALA_FUZZ_SECONDS on a copy of SEEDS (default fuzz/corpus/<name>).
macro(fala_fuzzer name)
  cmake_parse_arguments(_FF "" "SEEDS" "SOURCES;LIBS" ${ARGN})
  if(NOT _FF_SEEDS)
    set(_FF_SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  endif()
  set(_exe ${_fuzz_bin}/${name}_fuzzer)
  if(_fuzz_enabled)
    set(_objs "")
    foreach(_src IN ITEMS ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzzer.cpp ${_FF_SOURCES})
      _fala_fuzz_object(${_src} _o)
      list(APPEND _objs ${_o})
    endforeach()
    add_custom_command(
      OUTPUT ${_exe}
      COMMAND ${FALA_CLANGXX} ${_fuzz_flags} -fsanitize=fuzzer ${_objs} ${_FF_LIBS} -o ${_exe}
      DEPENDS ${_objs}
      COMMENT "Linking ${name}_fuzzer"
      VERBATIM)
    list(APPEND FALA_FUZZ_BINARIES ${_exe})
  endif()
  if(FALA_BUILD_TESTS)
    add_test(NAME fuzz.${name}
             COMMAND ${CMAKE_COMMAND} -DFUZZER=${_exe} -DSEEDS=${_FF_SEEDS} -DWORK=${_fuzz_bin}/run-${name}
                     -DSECONDS=${FALA_FUZZ_SECONDS} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
    if(NOT _fuzz_enabled)
      set_tests_properties(fuzz.${name} PROPERTIES DISABLED TRUE)
    endif()
  endif()
endmacro()

file(GLOB _core CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/core/src/*.cpp)
file(GLOB _phonetics CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/player/phonetics/src/*.cpp)
file(GLOB _visemes CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/player/visemes/src/*.cpp)
# The protocol reader checks [speech.tts] voice against espeak-ng's own voice list (tts_espeak.cpp).
set(_protocol ${_core} ${_phonetics} ${CMAKE_SOURCE_DIR}/stimuli/src/protocol.cpp
              ${CMAKE_SOURCE_DIR}/stimuli/src/tts_espeak.cpp ${CMAKE_SOURCE_DIR}/player/media/src/audio.cpp)
set(_protocol_libs -lespeak-ng -lsndfile -lcrypto)
set(_face ${_core} ${CMAKE_SOURCE_DIR}/player/face/src/gltf_loader.cpp
          ${CMAKE_SOURCE_DIR}/player/face/src/landmarks_io.cpp ${CMAKE_SOURCE_DIR}/player/face/src/mesh.cpp
          ${CMAKE_CURRENT_SOURCE_DIR}/tinygltf_impl.cpp)

fala_fuzzer(textgrid SOURCES ${_core} ${_phonetics} LIBS -lcrypto)
fala_fuzzer(lab SOURCES ${_core} ${_phonetics} LIBS -lcrypto)
fala_fuzzer(phone_durations SOURCES ${_core} ${_phonetics} LIBS -lcrypto)
fala_fuzzer(protocol SOURCES ${_protocol} LIBS ${_protocol_libs})
fala_fuzzer(viseme_model SOURCES ${_core} ${_phonetics} ${_visemes} LIBS -lcrypto)
fala_fuzzer(landmarks SOURCES ${_face} LIBS -lcrypto)
fala_fuzzer(gltf SOURCES ${_face} LIBS -lcrypto)
file(GLOB _study CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/study/src/*.cpp)
fala_fuzzer(trials_csv SOURCES ${_core} ${_study} ${CMAKE_SOURCE_DIR}/analysis/src/trials_csv.cpp
                               ${CMAKE_SOURCE_DIR}/analysis/src/trials_db.cpp
            LIBS -lsqlite3 -lcrypto)
fala_fuzzer(manifest SOURCES ${_protocol} ${CMAKE_SOURCE_DIR}/experiment/src/study_loader.cpp
                             ${CMAKE_SOURCE_DIR}/experiment/src/stimulus_check.cpp
                             ${CMAKE_SOURCE_DIR}/stimuli/src/set_check.cpp ${CMAKE_SOURCE_DIR}/stimuli/src/manifest.cpp
                             ${CMAKE_SOURCE_DIR}/stimuli/src/face_settings.cpp ${CMAKE_SOURCE_DIR}/stimuli/src/noise.cpp
                             ${CMAKE_SOURCE_DIR}/player/motion/src/face_life.cpp
            LIBS ${_protocol_libs})
fala_fuzzer(wav SOURCES ${_core} ${CMAKE_SOURCE_DIR}/player/media/src/audio.cpp LIBS -lsndfile -lcrypto)

if(_fuzz_enabled)
  add_custom_target(fala_fuzzers ALL DEPENDS ${FALA_FUZZ_BINARIES})
  add_dependencies(fala_fuzzers fala_version_header)
endif()
