# fala_library(<name> [DEPS <targets>...] [PRIVATE_DEPS <targets>...])
# Declares the static library of the calling folder: sources are the folder's
# src/*.cpp, public headers its include/. One library per folder, explicit deps.
function(fala_library name)
  cmake_parse_arguments(ARG "" "" "DEPS;PRIVATE_DEPS" ${ARGN})
  file(GLOB_RECURSE _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  if(_src)
    add_library(${name} STATIC ${_src})
    target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                       PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
    target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS} fala_warnings)
  else()
    add_library(${name} INTERFACE)
    target_include_directories(${name} INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
    target_link_libraries(${name} INTERFACE ${ARG_DEPS})
  endif()
  add_library(fala::${name} ALIAS ${name})
endfunction()

# fala_test(<module> [DEPS <targets>...]): one GoogleTest binary per tests/<module>
# folder from its *_test.cpp files, registered with CTest.
function(fala_test module)
  cmake_parse_arguments(ARG "" "" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
  if(NOT _src)
    return()
  endif()
  set(target ${module}_tests)
  add_executable(${target} ${_src})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} fala_test_support GTest::gtest_main GTest::gmock fala_warnings)
  gtest_discover_tests(${target} WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
                       PROPERTIES LABELS ${module} DISCOVERY_TIMEOUT 60)
endfunction()

add_library(fala_warnings INTERFACE)
target_compile_options(fala_warnings INTERFACE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wno-missing-field-initializers>)
