# Unit tests per module (tests/<module>/*_test.cpp) and end-to-end tests that
# drive the `fala` binary (tests/e2e). Fixtures live in tests/fixtures.
add_library(fala_test_support STATIC support/test_support.cpp support/reference.cpp)
target_include_directories(fala_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fala_test_support PUBLIC fala_core GTest::gtest PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(fala_test_support PUBLIC
  FALA_TEST_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  FALA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FALA_BINARY="$<TARGET_FILE:fala>")

foreach(module core study phonetics visemes motion face render media compose derive stimuli recordings experiment analysis e2e)
  add_subdirectory(${module})
endforeach()

# The tree is formatted as .clang-format says (CODE_STYLE.md): checked here, so CI fails on drift.
find_program(FALA_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(FALA_CLANG_FORMAT)
  add_test(NAME format.clang_format
           COMMAND ${CMAKE_COMMAND} -DCLANG_FORMAT=${FALA_CLANG_FORMAT} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/format_check.cmake)
  set_tests_properties(format.clang_format PROPERTIES LABELS format TIMEOUT 300)
else()
  message(STATUS "clang-format not found: the format.clang_format test is not registered")
endif()
