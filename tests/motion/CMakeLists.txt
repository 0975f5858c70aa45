fala_test(motion DEPS fala_motion fala_phonetics)
