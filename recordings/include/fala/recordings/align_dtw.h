// Aligning a take to its known text (docs/recordings.md "Alignment"): the
// text is spoken by the reference voice (espeak-ng pt-br), whose phone
// boundaries are known from its phoneme events; both signals become MFCC
// frames (mfcc.h, normalised, with deltas); dynamic time warping finds the
// cheapest monotonic correspondence of their frames (the approach of aeneas,
// Pettarin 2017; DTW: Sakoe & Chiba 1978); every reference boundary is carried
// through it onto the take, then refined (align_refine.h).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "fala/phonetics/phone.h"
#include "fala/recordings/mfcc.h"

namespace fala::recordings {

/// A warping path: pairs (i, j) of frames of sequence a and b, from (0, 0) to
/// (|a|−1, |b|−1), each step one of (1,1), (1,0), (0,1).
struct WarpPath {
  std::vector<std::pair<int32_t, int32_t>> steps;
  double cost = 0;  ///< accumulated distance / (|a| + |b|)
};

/// Symmetric DTW (Sakoe & Chiba 1978, P = 0: a diagonal step costs 2 d(i, j),
/// a horizontal or vertical one d(i, j)), Euclidean frame distance.
/// std::invalid_argument for empty sequences or more than kMaxDtwCells cells.
WarpPath dtw(const std::vector<std::vector<double>>& a, const std::vector<std::vector<double>>& b);
inline constexpr int64_t kMaxDtwCells = int64_t{40'000'000};

/// Where time `a_s` of sequence a falls in sequence b through `path` (frames
/// `hop_s` apart): the mean of the b frames matched to the a frame at a_s,
/// interpolated linearly between neighbouring a frames.
double mapTime(const WarpPath& path, double a_s, double hop_s);

struct AlignOptions {
  MfccOptions mfcc;
  /// Signal kept around the speech of each side (the reference's first to last
  /// phone, the take's onset to its end), so that DTW starts and ends in quiet.
  double margin_s = 0.100;
  bool refine = true;            ///< align_refine.h
  double refineReach_s = 0.040;  ///< largest move of a boundary by the refinement
  double onsetFrame_s = 0.010;   ///< the energy detector's frame (OnsetOptions::frame_s)
  /// Frequency warps tried on the take (MfccOptions::warp); the one whose DTW
  /// path costs least is kept.
  std::vector<double> warps = {0.84, 0.88, 0.92, 0.96, 1.0, 1.04, 1.08, 1.12, 1.16, 1.2, 1.25};
  /// Shortest phone written (the TextGrid reader refuses zero-length intervals).
  double minPhone_s = 0.010;
};

struct AlignResult {
  phonetics::Transcription transcription;  ///< on the take's clock: pauses, phones, words
  double cost = 0;                         ///< the DTW path's mean distance
  double warp = 1.0;                       ///< the frequency warp kept
};

/// Carries the reference's phones and words onto the take. `take_speech` is
/// the take's speech span [start, end] in seconds (onset.h).
AlignResult alignToReference(std::span<const double> reference, int referenceRate,
                             const phonetics::Transcription& referenceText, std::span<const double> take,
                             int takeRate, double takeSpeechStart_s, double takeSpeechEnd_s,
                             const AlignOptions& options = {});

}  // namespace fala::recordings
