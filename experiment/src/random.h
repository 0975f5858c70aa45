// The experiment's seeded randomness (schedules, simulated observers): the
// project's portable SplitMix64 (fala/core/random.h), so that a schedule's
// seed reproduces it with any standard library.
#pragma once

#include "fala/core/random.h"

namespace fala::experiment::detail {

using fala::SplitMix64;

}  // namespace fala::experiment::detail
