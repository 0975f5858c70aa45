# The clip tests decode with the FFmpeg libraries directly, independently of
# fala_media's own ClipReader.
fala_test(media DEPS fala_media PkgConfig::FFMPEG PkgConfig::SNDFILE)
