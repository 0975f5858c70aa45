fala_test(recordings DEPS fala_recordings fala_stimuli)
if(TARGET recordings_tests)
  add_dependencies(recordings_tests fala)
endif()
