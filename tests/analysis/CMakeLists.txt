fala_test(analysis DEPS fala_analysis)
