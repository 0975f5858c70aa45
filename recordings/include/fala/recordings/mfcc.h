// Mel-frequency cepstral coefficients of a mono signal, for the aligner
// (align_dtw.h). The frames, filters and cepstra are defined in Hz and
// seconds, not in samples, so two signals at different sample rates give
// comparable features (the reference voice is 22050 Hz, a camera 48000 Hz).
//
// Per frame t (centre t · hop_s): pre-emphasis y[n] = x[n] − 0.97 x[n−1], a
// Hamming window of window_s, |FFT|² (zero-padded to a power of two), a bank
// of triangular filters equally spaced on the mel scale
// mel(f) = 2595 log10(1 + f / 700) (O'Shaughnessy 1987) between low_hz and
// high_hz, the log of each filter's energy (floored at 1e-10), then the
// DCT-II of the log energies; coefficients 1 … count (c0, the level, is left
// out: a recording and the reference voice differ in level, not in phones).
#pragma once

#include <span>
#include <vector>

namespace fala::recordings {

struct MfccOptions {
  double window_s = 0.025;  ///< analysis window (Hamming)
  double hop_s = 0.005;     ///< frame step: the aligner's time resolution
  int filters = 40;
  int coefficients = 12;  ///< c1 … c12
  double low_hz = 100;
  double high_hz = 6000;  ///< times the largest warp, below the Nyquist frequency of 16 kHz audio
  /// Frequency warp: every filter edge is multiplied by it (vocal tract length
  /// normalisation, Lee & Rose 1996: a shorter tract has higher formants, and a
  /// warp > 1 brings them back onto the reference's filters).
  double warp = 1.0;
};

/// Feature frames: frames[t] has `coefficients` values; frame t is centred on t · hop_s.
struct Features {
  double hop_s = 0.005;
  std::vector<std::vector<double>> frames;
};

/// MFCCs of `samples` at `sampleRate` Hz. Throws std::invalid_argument when
/// the rate cannot hold high_hz · warp (rate ≤ 2 · high_hz · warp) or the options are unusable.
Features mfcc(std::span<const double> samples, int sampleRate, const MfccOptions& options = {});

/// Each coefficient to zero mean and unit variance over the frames
/// (cepstral mean and variance normalisation: removes the channel and part of
/// the speaker). Then the first differences of every coefficient, over ±2
/// frames (regression slope), are appended to each frame.
void normalizeAndAddDeltas(Features& features);

/// In-place radix-2 complex FFT of re/im (size a power of two; std::invalid_argument otherwise).
void fft(std::vector<double>& re, std::vector<double>& im);

}  // namespace fala::recordings
