# The session window: the voting window (§VI, Fig. 13) around the experiment's
# trial flow, in GLFW + Dear ImGui + OpenGL 3.3 core (docs/session-gui.md).
# Its header keeps the experiment's include path and namespace
# (fala/experiment/voting_window.h, fala::experiment).
fala_library(fala_session_window DEPS fala_experiment
             PRIVATE_DEPS PkgConfig::IMGUI glfw PkgConfig::OPENGL fala_render Threads::Threads)
