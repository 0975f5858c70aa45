fala_test(compose DEPS fala_compose)
