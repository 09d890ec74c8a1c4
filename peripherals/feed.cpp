// Constant-feed replay of a setpoint stream on dy10::Interpolator; no second interpolator is written here.
#include "feed.h"

#include <stdexcept>
#include <string>

#include "dy10/stream.h"

namespace vepro::periph {

SetpointBlock resample(const SetpointBlock& in, int64_t feed) {
  if (feed == 0 || feed < -kFeedMax || feed > kFeedMax)
    throw std::invalid_argument("feed " + std::to_string(feed) + " per-mille is outside -1000..1000 or zero");
  SetpointBlock out;
  out.dim = in.dim;
  const size_t n = in.size();
  if (n == 0) return out;
  const bool backwards = feed < 0;
  const size_t dim = static_cast<size_t>(in.dim);
  dy10::Interpolator phase(n, kFeedMax);
  if (backwards) phase.seek(n - 1);

  // `move` is the setpoint whose arrival move the row lies on; `reached` the setpoint passed or hit, if any.
  auto put = [&](size_t move, std::optional<size_t> reached) {
    size_t i = phase.index();
    int64_t fraction = phase.fraction();
    for (size_t k = 0; k < dim; ++k) {
      int64_t here = in.axes[i * dim + k];
      int64_t v = fraction == 0 ? here : phase.interpolate(here, in.axes[(i + 1) * dim + k]);
      out.axes.push_back(static_cast<int32_t>(v));
    }
    out.plc.push_back(in.plc[move]);
    uint8_t flags = in.flags[move] & kRapid;
    int32_t event = 0;
    if (reached && (in.flags[*reached] & kEvent)) flags |= kEvent, event = in.event[*reached];
    out.flags.push_back(flags);
    out.event.push_back(event);
  };

  put(phase.index(), phase.index());
  while (backwards ? !phase.at_start() : !phase.at_end()) {
    size_t before = phase.index();
    bool before_on_sample = phase.fraction() == 0;
    phase.tick(feed);
    size_t i = phase.index();
    bool on_sample = phase.fraction() == 0;
    if (!backwards) {
      size_t move = on_sample ? i : i + 1;
      put(move, i > before ? std::optional<size_t>(i) : std::nullopt);
    } else {
      // |feed| <= f_max: at most one setpoint is reached per tick.
      size_t candidate = before_on_sample ? before - 1 : before;
      bool reached = i < candidate || (i == candidate && on_sample);
      put(i + 1, reached ? std::optional<size_t>(candidate) : std::nullopt);
    }
  }
  return out;
}

}  // namespace vepro::periph
