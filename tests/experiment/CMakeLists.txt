fala_test(experiment DEPS fala_experiment)
# The real voting window under xvfb-run (issue 5, "Proof").
add_subdirectory(gui)
