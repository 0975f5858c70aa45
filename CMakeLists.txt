cmake_minimum_required(VERSION 3.25)
project(fala VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Speech-synchronized 3D talking head for Brazilian Portuguese and its intelligibility-experiment platform")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(FALA_BUILD_TESTS "Build the test suite" ON)
option(FALA_BUILD_BENCH "Build the benchmarks" ON)
option(FALA_FUZZERS "Build the libFuzzer targets and their fuzz.* tests (needs clang; skipped with a message without it)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(FalaHelpers)
include(FalaVersion)
include(FalaDependencies)

# Where run-time data (viseme tables, protocols) is found when not installed.
set(FALA_SOURCE_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR}/data)

if(FALA_BUILD_TESTS)
  enable_testing()
endif()

# Library dependency order (see docs/ARCHITECTURE.md):
#   core <- player/* <- stimuli <- experiment, recordings ;  core <- study <- experiment, analysis
add_subdirectory(core)
add_subdirectory(study)
add_subdirectory(player)
add_subdirectory(plots)
add_subdirectory(stimuli)
add_subdirectory(recordings)
add_subdirectory(experiment)
add_subdirectory(analysis)
add_subdirectory(app)
add_subdirectory(tools)
if(FALA_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(FALA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FALA_FUZZERS)
  add_subdirectory(fuzz)
endif()

install(DIRECTORY data/ DESTINATION share/fala)
install(DIRECTORY protocols/ DESTINATION share/fala/protocols)
