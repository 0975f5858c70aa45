fala_test(study DEPS fala_study)
