fala_test(recordings DEPS fala_recordings fala_stimuli)
