# Composition (paper §II, Fig. 1, last step): trajectories → rig → frames → a clip with its audio.
fala_library(fala_compose DEPS fala_motion fala_face fala_render fala_media fala_phonetics)
