# Fiducial-point trajectories (paper eq. 1) sampled on the audio clock.
fala_library(fala_motion DEPS fala_visemes glm::glm PRIVATE_DEPS tomlplusplus::tomlplusplus)
