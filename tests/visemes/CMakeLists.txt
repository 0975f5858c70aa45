fala_test(visemes DEPS fala_visemes)
