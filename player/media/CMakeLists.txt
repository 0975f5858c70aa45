# Audio files (libsndfile), video+PCM clips (FFmpeg libraries), audio output clock (OpenAL Soft).
fala_library(fala_media DEPS fala_core PRIVATE_DEPS PkgConfig::SNDFILE PkgConfig::FFMPEG PkgConfig::OPENAL Threads::Threads)
