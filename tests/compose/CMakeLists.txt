# Composition tests: clips decoded with the FFmpeg libraries directly (the
# oracle, independent of fala_media's ClipReader), image measures on frames
# rendered through EGL surfaceless (no display), `fala render` and
# `fala preview` end to end.
fala_test(compose DEPS fala_compose fala_visemes fala_phonetics PkgConfig::FFMPEG PkgConfig::SNDFILE)
target_sources(compose_tests PRIVATE ffmpeg_probe.cpp)
add_dependencies(compose_tests fala)

# The live preview needs a display: its test is a separate binary run under
# xvfb-run as one ctest entry, with OpenAL Soft's null output driver.
add_executable(compose_preview_tests preview/preview_test.cpp)
target_link_libraries(compose_preview_tests PRIVATE fala_render fala_test_support GTest::gtest_main fala_warnings)
add_dependencies(compose_preview_tests fala)
find_program(FALA_XVFB_RUN xvfb-run)
if(FALA_XVFB_RUN)
  add_test(NAME compose.preview
           COMMAND ${FALA_XVFB_RUN} -a -s "-screen 0 1280x1024x24" env ALSOFT_DRIVERS=null
                   $<TARGET_FILE:compose_preview_tests>)
  set_tests_properties(compose.preview PROPERTIES LABELS compose TIMEOUT 180)
else()
  message(STATUS "xvfb-run not found: the preview test is not registered")
endif()
