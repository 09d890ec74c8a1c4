// SIL-limited integer interpolation, rapid moves over the safe Z, and setpoint emission in blocks.
#include "dcu.h"

#include <algorithm>
#include <cstdlib>
#include <string>

#include "fault.h"

namespace vepro::periph {

void SetpointBlock::append(const SetpointBlock& more) {
  axes.insert(axes.end(), more.axes.begin(), more.axes.end());
  plc.insert(plc.end(), more.plc.begin(), more.plc.end());
  event.insert(event.end(), more.event.begin(), more.event.end());
  flags.insert(flags.end(), more.flags.begin(), more.flags.end());
}

Dcu::Dcu(DcuConfig config, SetpointSink& sink, size_t block_rows)
    : config_(config), sink_(sink), block_rows_(std::max<size_t>(block_rows, 1)) {
  if (config_.dim < 1 || config_.dim > kMaxAxis)
    throw std::invalid_argument("DIM " + std::to_string(config_.dim) + " is outside 1..15");
  if (config_.sil < 1) throw std::invalid_argument("SIL " + std::to_string(config_.sil) + " must be at least 1 count");
  block_.dim = config_.dim;
  block_.axes.reserve(block_rows_ * static_cast<size_t>(config_.dim));
  block_.plc.reserve(block_rows_);
  block_.event.reserve(block_rows_);
  block_.flags.reserve(block_rows_);
}

void Dcu::check_position(std::span<const int32_t> position) const {
  if (position.size() != static_cast<size_t>(config_.dim))
    throw std::invalid_argument("DCU position has " + std::to_string(position.size()) + " axes, DIM is " +
                                std::to_string(config_.dim));
}

std::optional<std::span<const int32_t>> Dcu::tool_position() const {
  if (!have_current_) return std::nullopt;
  return std::span<const int32_t>(current_.data(), static_cast<size_t>(config_.dim));
}

void Dcu::start_at(std::span<const int32_t> position, bool output) {
  std::copy(position.begin(), position.end(), current_.begin());
  have_current_ = true;
  if (output) emit(current_, 0);
}

void Dcu::out(const Curve& curve, std::span<int32_t> position, const Motion& motion) {
  check_position(position);
  int dim = config_.dim;
  if (curve.axes() >> (dim + 1))
    fault(FaultKind::kCurve, "the curve has an axis beyond DIM " + std::to_string(dim));
  if (!have_current_) start_at(position, motion.output);

  std::array<const int32_t*, kMaxAxis> column{};
  Point p{};
  for (int a = 1; a <= dim; ++a) {
    if (curve.has_axis(a))
      column[a - 1] = curve.axis(a).data();
    else
      p[a - 1] = position[a - 1];
  }
  for (size_t piece = 0; piece < curve.piece_count(); ++piece) {
    auto [begin, end] = curve.piece(piece);
    for (size_t i = begin; i < end; ++i) {
      for (int k = 0; k < dim; ++k)
        if (column[k]) p[k] = column[k][i];
      if (i == begin) {
        if (p != current_) rapid_to(p, motion);
      } else {
        line_to(p, motion, 0);
      }
    }
  }
  std::copy_n(current_.begin(), dim, position.begin());
}

void Dcu::move_to(std::span<int32_t> position, const Motion& motion) {
  check_position(position);
  if (!have_current_) start_at(position, motion.output);
  Point target{};
  std::copy(position.begin(), position.end(), target.begin());
  line_to(target, motion, 0);
}

void Dcu::rapid_to(const Point& target, const Motion& motion) {
  auto leg = [&](const Point& to) {
    if (to != current_) line_to(to, motion, kRapid);
  };
  if (motion.safe_z && config_.dim >= 3) {
    Point up = current_;
    up[2] = *motion.safe_z;
    leg(up);
    Point across = target;
    across[2] = *motion.safe_z;
    leg(across);
  }
  leg(target);
}

void Dcu::line_to(const Point& target, const Motion& motion, uint8_t flags) {
  if (!motion.output) {
    current_ = target;
    return;
  }
  if (!motion.interpolate) {
    emit(target, flags);
    return;
  }
  int dim = config_.dim;
  std::array<int64_t, kMaxAxis> delta{};
  int64_t longest = 0;
  for (int k = 0; k < dim; ++k) {
    delta[k] = int64_t{target[k]} - current_[k];
    longest = std::max(longest, std::abs(delta[k]));
  }
  if (longest == 0) return;
  int64_t steps = (longest + config_.sil - 1) / config_.sil;
  if (steps == 1) {
    emit(target, flags);
    return;
  }
  // Exact integer DDA: point i is start + floor((delta * i + steps / 2) / steps), so the last point is the target.
  Point start = current_, p = current_;
  std::array<int64_t, kMaxAxis> whole{}, rest{}, acc{};
  for (int k = 0; k < dim; ++k) {
    int64_t q = delta[k] / steps, r = delta[k] % steps;
    if (r < 0) r += steps, --q;
    whole[k] = q, rest[k] = r, acc[k] = steps / 2;
  }
  std::array<int64_t, kMaxAxis> value{};
  for (int k = 0; k < dim; ++k) value[k] = start[k];
  for (int64_t i = 1; i <= steps; ++i) {
    for (int k = 0; k < dim; ++k) {
      value[k] += whole[k];
      acc[k] += rest[k];
      if (acc[k] >= steps) acc[k] -= steps, ++value[k];
      p[k] = static_cast<int32_t>(value[k]);
    }
    emit(p, flags);
  }
}

void Dcu::emit(const Point& p, uint8_t flags) {
  current_ = p;
  block_.axes.insert(block_.axes.end(), p.begin(), p.begin() + config_.dim);
  int32_t value = 0;
  if (!events_.empty()) {
    flags |= kEvent;
    value = events_.front();
    events_.pop_front();
  }
  block_.plc.push_back(plc_.word());
  block_.event.push_back(value);
  block_.flags.push_back(flags);
  ++emitted_;
  if (block_.size() >= block_rows_) flush_block();
}

void Dcu::flush_block() {
  if (block_.size() == 0) return;
  sink_.write(block_);
  block_.clear();
}

void Dcu::finish(std::span<const int32_t> position) {
  check_position(position);
  if (!events_.empty() && !have_current_) start_at(position, true);
  while (!events_.empty()) emit(current_, 0);
  flush_block();
}

}  // namespace vepro::periph
