fala_test(stimuli DEPS fala_stimuli PkgConfig::SNDFILE)
