// Regenerates data/demo/eu-falo-papa.wav from data/demo/eu-falo-papa.TextGrid:
// fala's synthetic speech-like signal (fala/compose/speech_like.h), NOT a
// recording and not speech — a 22050 Hz mono 16-bit track whose voiced,
// fricative, closure and silent stretches follow the phone tier exactly.
//
//   build-x/tools/make_demo_audio data/demo/eu-falo-papa.TextGrid data/demo/eu-falo-papa.wav
//
// tests/compose/demo_audio_test.cpp checks that the committed file is what
// this program writes.
#include <cstdio>
#include <exception>

#include "fala/compose/speech_like.h"
#include "fala/media/audio.h"
#include "fala/phonetics/transcription_io.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s <transcription.TextGrid> <out.wav>\n", argv[0]);
    return 2;
  }
  try {
    const fala::phonetics::Transcription t = fala::phonetics::readTranscription(argv[1]);
    const fala::media::AudioBuffer audio = fala::compose::speechLike(t);
    fala::media::writeWav(argv[2], audio);
    std::printf("wrote %s: %lld samples at %d Hz (%.3f s)\n", argv[2], static_cast<long long>(audio.frames()),
                audio.sampleRate, audio.duration_s());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_demo_audio: %s\n", e.what());
    return 2;
  }
}
