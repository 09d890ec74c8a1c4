// Curve register storage: axis columns, pieces, slices and the copy-on-write register slot.
#include "curve.h"

#include <algorithm>
#include <bit>
#include <string>

#include "fault.h"

namespace vepro::periph {

int Curve::dimension() const { return std::popcount(axes_); }

std::span<const int32_t> Curve::axis(int a) const {
  if (!has_axis(a)) fault(FaultKind::kCurve, "axis " + std::to_string(a) + " is not present in the curve");
  return columns_[a];
}

std::span<int32_t> Curve::axis_mut(int a) {
  if (!has_axis(a)) fault(FaultKind::kCurve, "axis " + std::to_string(a) + " is not present in the curve");
  return columns_[a];
}

void Curve::check_pieces(const std::vector<uint32_t>& starts, size_t length) const {
  if (length == 0 ? !starts.empty() : (starts.empty() || starts.front() != 0))
    fault(FaultKind::kCurve, "piece list must start at element 0 of a non-empty curve");
  for (size_t i = 1; i < starts.size(); ++i)
    if (starts[i] <= starts[i - 1] || starts[i] >= length)
      fault(FaultKind::kCurve, "piece start " + std::to_string(starts[i]) + " is out of order or beyond the length " +
                                   std::to_string(length));
}

void Curve::set_axis(int a, std::vector<int32_t> values, std::vector<uint32_t> starts) {
  if (a < 1 || a > kMaxAxis) fault(FaultKind::kCurve, "axis " + std::to_string(a) + " is outside 1..15");
  if (starts.empty() && !values.empty()) starts = {0};
  check_pieces(starts, values.size());
  bool alone = (axes_ & ~(AxisMask{1} << a)) == 0;
  if (!alone && values.size() != length_)
    fault(FaultKind::kCurve, "axis " + std::to_string(a) + " has " + std::to_string(values.size()) +
                                 " elements but the curve's other axes have " + std::to_string(length_));
  if (!alone && starts != starts_)
    fault(FaultKind::kCurve, "axis " + std::to_string(a) + " is cut into " + std::to_string(starts.size()) +
                                 " pieces unlike the curve's other axes (" + std::to_string(starts_.size()) + ")");
  length_ = values.size();
  starts_ = std::move(starts);
  columns_[a] = std::move(values);
  axes_ |= AxisMask{1} << a;
}

void Curve::remove_axis(int a) {
  if (!has_axis(a)) return;
  columns_[a].clear();
  axes_ &= ~(AxisMask{1} << a);
  if (axes_ == 0) length_ = 0, starts_.clear();
}

void Curve::set_pieces(std::vector<uint32_t> starts) {
  check_pieces(starts, length_);
  starts_ = std::move(starts);
}

std::pair<size_t, size_t> Curve::piece(size_t p) const {
  if (p >= starts_.size())
    fault(FaultKind::kCurve, "piece " + std::to_string(p) + " of a curve with " + std::to_string(starts_.size()));
  return {starts_[p], p + 1 < starts_.size() ? starts_[p + 1] : length_};
}

int32_t Curve::at(int a, size_t index) const {
  auto values = axis(a);
  if (index >= values.size())
    fault(FaultKind::kCurve, "element " + std::to_string(index) + " of a curve of length " + std::to_string(length_));
  return values[index];
}

Curve Curve::slice(size_t first, size_t last) const {
  size_t lo = std::min(first, last), hi = std::max(first, last);
  if (hi >= length_)
    fault(FaultKind::kCurve, "elements " + std::to_string(first) + ".." + std::to_string(last) +
                                 " of a curve of length " + std::to_string(length_));
  bool reversed = first > last;
  // Piece boundaries inside [lo, hi], as starts relative to the slice in its output order.
  std::vector<uint32_t> cuts;  // element index (absolute) where a new piece begins, lo < cut <= hi
  for (uint32_t s : starts_)
    if (s > lo && s <= hi) cuts.push_back(s);
  std::vector<uint32_t> starts{0};
  size_t n = hi - lo + 1;
  if (!reversed) {
    for (uint32_t c : cuts) starts.push_back(static_cast<uint32_t>(c - lo));
  } else {
    for (auto it = cuts.rbegin(); it != cuts.rend(); ++it) starts.push_back(static_cast<uint32_t>(hi + 1 - *it));
  }
  Curve out;
  out.axes_ = axes_;
  out.length_ = axes_ ? n : 0;
  out.starts_ = axes_ ? std::move(starts) : std::vector<uint32_t>{};
  for (int a = 1; a <= kMaxAxis; ++a) {
    if (!has_axis(a)) continue;
    auto begin = columns_[a].begin() + static_cast<std::ptrdiff_t>(lo);
    out.columns_[a].assign(begin, begin + static_cast<std::ptrdiff_t>(n));
    if (reversed) std::reverse(out.columns_[a].begin(), out.columns_[a].end());
  }
  return out;
}

Curve Curve::concatenated(const Curve& tail) const {
  if (axes_ == 0) return tail;
  if (tail.axes_ == 0) return *this;
  if (tail.axes_ != axes_) fault(FaultKind::kCurve, "concatenated curves have different axes");
  Curve out = *this;
  for (int a = 1; a <= kMaxAxis; ++a)
    if (has_axis(a)) out.columns_[a].insert(out.columns_[a].end(), tail.columns_[a].begin(), tail.columns_[a].end());
  for (uint32_t s : tail.starts_) out.starts_.push_back(static_cast<uint32_t>(s + length_));
  out.length_ = length_ + tail.length_;
  return out;
}

SplitWords split_pieces(std::span<const uint32_t> words, bool reversed) {
  SplitWords out;
  out.values.reserve(words.size());
  bool new_piece = true;
  auto take = [&](uint32_t w) {
    int32_t v = static_cast<int32_t>(w);
    if (v == kPieceSeparator) {
      new_piece = true;
      return;
    }
    if (new_piece) out.piece_starts.push_back(static_cast<uint32_t>(out.values.size())), new_piece = false;
    out.values.push_back(v);
  };
  if (reversed)
    for (auto it = words.rbegin(); it != words.rend(); ++it) take(*it);
  else
    for (uint32_t w : words) take(w);
  return out;
}

std::string axis_name(int axis) {
  static const char* const names[] = {"", "x", "y", "z", "a", "b", "c", "u", "v", "w"};
  return axis >= 1 && axis <= 9 ? names[axis] : "axis" + std::to_string(axis);
}

Curve& CurveSlot::edit() {
  if (!curve_ || !exclusive_) {
    curve_ = curve_ ? std::make_shared<Curve>(*curve_) : std::make_shared<Curve>();
    exclusive_ = true;
  }
  return *curve_;
}

void CurveSlot::assign(Curve curve) {
  curve_ = std::make_shared<Curve>(std::move(curve));
  exclusive_ = true;
}

void CurveSlot::share_from(CurveSlot& source) {
  if (this == &source) return;
  curve_ = source.curve_;
  exclusive_ = source.exclusive_ = false;
}

const Curve& CurveSlot::empty() {
  static const Curve none;
  return none;
}

}  // namespace vepro::periph
