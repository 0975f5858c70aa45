# Rendering tests in two binaries:
#  - render_tests: offscreen through EGL surfaceless, need no display (every *_test.cpp here);
#  - render_window_tests: a real GLFW window, run through xvfb-run as one ctest entry.
# Both share the small synthetic meshes of test_meshes.cpp, so they do not depend on the head generator.
add_library(render_test_meshes STATIC test_meshes.cpp)
target_include_directories(render_test_meshes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(render_test_meshes PUBLIC fala_render glm::glm PRIVATE fala_warnings)

file(GLOB _offscreen CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
add_executable(render_tests ${_offscreen})
target_link_libraries(render_tests PRIVATE render_test_meshes fala_render fala_test_support GTest::gtest_main
                                           fala_warnings)
gtest_discover_tests(render_tests WORKING_DIRECTORY ${CMAKE_BINARY_DIR} TEST_PREFIX "render."
                     PROPERTIES LABELS render DISCOVERY_TIMEOUT 60)

add_executable(render_window_tests window/window_test.cpp)
target_link_libraries(render_window_tests PRIVATE render_test_meshes fala_render fala_test_support
                                                  GTest::gtest_main fala_warnings)
find_program(FALA_XVFB_RUN xvfb-run)
find_program(FALA_XDOTOOL xdotool)
if(FALA_XDOTOOL)
  target_compile_definitions(render_window_tests PRIVATE FALA_XDOTOOL="${FALA_XDOTOOL}")
endif()
if(FALA_XVFB_RUN)
  add_test(NAME render.window
           COMMAND ${FALA_XVFB_RUN} -a -s "-screen 0 1280x1024x24" $<TARGET_FILE:render_window_tests>)
  set_tests_properties(render.window PROPERTIES LABELS render TIMEOUT 120)
else()
  message(STATUS "xvfb-run not found: the render window tests are not registered")
endif()
