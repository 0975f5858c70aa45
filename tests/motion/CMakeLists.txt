fala_test(motion DEPS fala_motion)
