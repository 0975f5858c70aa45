// FrameRate and framesCovering (clip.h): exact frame timing, never accumulated.
#include <cmath>
#include <stdexcept>

#include "fala/media/clip.h"

namespace fala::media {

__extension__ typedef __int128 Int128;  // frames × num may exceed 64 bits for long audio

FrameRate FrameRate::fromDouble(double fps) {
  if (!std::isfinite(fps) || fps <= 0.0) throw std::invalid_argument("frame rate must be a positive number");
  const double whole = std::round(fps);
  if (std::fabs(fps - whole) < 1e-9 && whole <= 1e6) return {static_cast<int>(whole), 1};
  // NTSC-family rates (29.97 = 30000/1001 …) are written rounded to 2–3 decimals.
  const double ntsc = std::round(fps * 1.001);
  if (ntsc >= 1.0 && std::fabs(fps - ntsc * 1000.0 / 1001.0) < 0.005)
    return {static_cast<int>(ntsc) * 1000, 1001};
  FrameRate best{static_cast<int>(std::max(1.0, whole)), 1};
  double bestErr = std::fabs(fps - best.fps());
  for (int den = 2; den <= 1001; ++den) {
    const double num = std::round(fps * den);
    if (num < 1.0 || num > 2e9) continue;
    const double err = std::fabs(fps - num / den);
    if (err < bestErr) {
      bestErr = err;
      best = {static_cast<int>(num), den};
    }
  }
  return best;
}

int64_t framesCovering(double duration_s, FrameRate fps) {
  if (!(duration_s > 0.0)) return 0;
  return static_cast<int64_t>(std::ceil(duration_s * fps.num / fps.den - 1e-9));
}

int64_t framesCovering(const AudioBuffer& audio, FrameRate fps) {
  if (audio.sampleRate <= 0 || audio.frames() <= 0) return 0;
  // ceil(frames / rate × num / den) in integers: no rounding at exact multiples.
  const Int128 numer = static_cast<Int128>(audio.frames()) * fps.num;
  const Int128 denom = static_cast<Int128>(audio.sampleRate) * fps.den;
  return static_cast<int64_t>((numer + denom - 1) / denom);
}

}  // namespace fala::media
