# Plots: the one PLplot wrapper (PlotFile) and the pictures of trajectories
# and articulation (`fala demo`, `fala articulation`). Kept out of the motion
# library so that the pipeline's libraries do not link PLplot.
fala_library(fala_plots DEPS fala_core fala_motion PkgConfig::PLPLOT)
