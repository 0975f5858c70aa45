# A lab's own speaker: raw takes -> cut, converted, aligned recordings (docs/recordings.md).
fala_library(fala_recordings DEPS fala_stimuli fala_player PRIVATE_DEPS PkgConfig::FFMPEG)
