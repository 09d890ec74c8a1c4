// DCU feedrate control: a setpoint stream replayed at a constant feedrate by the ΔY10 variable-rate interpolator.
#pragma once

#include <cstdint>

#include "setpoint.h"

namespace vepro::periph {

inline constexpr int64_t kFeedMax = 1000;  // f_max: feedrates are per-mille of the programmed rate

// One output setpoint per interpolator tick at feedrate `feed` (-kFeedMax..kFeedMax, not 0; negative replays the
// stream backwards from its end). At +kFeedMax the stream is reproduced exactly. Each output row takes the PLC
// word and rapid flag of the move it lies on; an event rides on the row that reaches or passes its setpoint.
// Throws std::invalid_argument for a feed outside the range.
SetpointBlock resample(const SetpointBlock& stream, int64_t feed);

}  // namespace vepro::periph
