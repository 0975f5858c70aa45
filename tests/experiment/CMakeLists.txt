fala_test(experiment DEPS fala_experiment)
