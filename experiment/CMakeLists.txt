# Sessions, their logic: schedules, the SQLite response store (through
# fala_study), sessions and the trial flow, playback of a clip on the audio
# clock, simulated subjects and their observer model. No window, no GUI
# library: the voting window is fala_session_window (window/).
fala_library(fala_experiment DEPS fala_stimuli fala_study PRIVATE_DEPS nlohmann_json::nlohmann_json Threads::Threads)
add_subdirectory(window)
