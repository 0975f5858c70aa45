fala_test(experiment DEPS fala_experiment fala_session_window)
# The crash-resume test runs the `fala` binary.
add_dependencies(experiment_tests fala)
# The real voting window under xvfb-run (issue 5, "Proof").
add_subdirectory(gui)
