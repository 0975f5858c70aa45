fala_test(core DEPS fala_core)
