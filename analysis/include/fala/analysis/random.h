// Portable seeded randomness for the analysis (bootstrap, parametric
// bootstrap, simulated studies): SplitMix64 (Steele, Lea & Flood 2014) and
// samplers with fixed, documented algorithms. <random>'s distributions are not
// used: their algorithms are implementation-defined, so a seed would give other
// numbers with another standard library. The generator is core's, shared
// with the experiment's schedules.
#pragma once

#include "fala/core/random.h"

namespace fala::analysis {

using fala::SplitMix64;  // fala/core/random.h

/// Standard normal deviate by inversion of one open uniform (Wichura 1988, AS 241, PPND16:
/// relative error about 1e-16).
double standardNormal(SplitMix64& rng);

/// The standard normal quantile Φ⁻¹(p), 0 < p < 1 (Wichura 1988, AS 241).
double normalQuantile(double p);

/// Binomial(n, p) count as the sum of n Bernoulli draws `uniform() < p` (exact for any n, p; O(n)).
int binomial(SplitMix64& rng, int n, double p);

}  // namespace fala::analysis
