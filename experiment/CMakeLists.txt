# Sessions: schedules, the voting window, playback, the SQLite response store, simulated subjects.
fala_library(fala_experiment DEPS fala_stimuli fala_study PRIVATE_DEPS nlohmann_json::nlohmann_json PkgConfig::IMGUI glfw PkgConfig::OPENGL PkgConfig::OPENAL Threads::Threads)
