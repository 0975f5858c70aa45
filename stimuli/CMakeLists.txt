# Stimulus sets: protocols, speech sources, noise at an SNR over the logatome, conditions, manifest, verify.
fala_library(fala_stimuli DEPS fala_player PRIVATE_DEPS tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PkgConfig::ESPEAK Threads::Threads)
