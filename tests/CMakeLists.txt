# Unit tests per module (tests/<module>/*_test.cpp) and end-to-end tests that
# drive the `fala` binary (tests/e2e). Fixtures live in tests/fixtures.
add_library(fala_test_support STATIC support/test_support.cpp)
target_include_directories(fala_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fala_test_support PUBLIC fala_core GTest::gtest)
target_compile_definitions(fala_test_support PUBLIC
  FALA_TEST_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/fixtures"
  FALA_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  FALA_BINARY="$<TARGET_FILE:fala>")

foreach(module core study phonetics visemes motion face render media compose stimuli experiment analysis e2e)
  add_subdirectory(${module})
endforeach()
