// A curve register's contents: equal-length int32 vectors, one per present axis (1..15), cut into pieces.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace vepro::periph {

inline constexpr int kMaxAxis = 15;
// A memory row whose words all hold this value separates base sets (pieces) when curves are loaded.
inline constexpr int32_t kPieceSeparator = std::numeric_limits<int32_t>::min();

using AxisMask = uint16_t;  // bit k set: axis k present; bit 0 is never used

class Curve {
 public:
  Curve() = default;

  AxisMask axes() const { return axes_; }
  int dimension() const;
  size_t length() const { return length_; }
  bool has_axis(int axis) const { return axis >= 1 && axis <= kMaxAxis && (axes_ >> axis & 1u); }

  // Values of a present axis; a fault names the missing axis otherwise.
  std::span<const int32_t> axis(int axis) const;
  std::span<int32_t> axis_mut(int axis);

  // Sets (or replaces) one axis. Its length must equal the other axes' and its pieces theirs, unless it is
  // the only axis. An empty `piece_starts` means one piece.
  void set_axis(int axis, std::vector<int32_t> values, std::vector<uint32_t> piece_starts = {});
  void remove_axis(int axis);
  // Replaces the piece list of a curve that has axes (sorted, unique, first 0, all < length).
  void set_pieces(std::vector<uint32_t> piece_starts);

  // Start index of every piece; {0} for a non-empty single-piece curve, {} for an empty one.
  const std::vector<uint32_t>& piece_starts() const { return starts_; }
  size_t piece_count() const { return starts_.size(); }
  // Half-open element range [begin, end) of piece p.
  std::pair<size_t, size_t> piece(size_t p) const;

  // Elements first..last inclusive (first > last: reversed) with their pieces; bounds are checked.
  Curve slice(size_t first, size_t last) const;
  // This curve followed by `tail` (same axes required); the tail's pieces stay pieces.
  Curve concatenated(const Curve& tail) const;

  int32_t at(int axis, size_t index) const;

  friend bool operator==(const Curve&, const Curve&) = default;

 private:
  void check_pieces(const std::vector<uint32_t>& starts, size_t length) const;

  AxisMask axes_ = 0;
  size_t length_ = 0;
  std::array<std::vector<int32_t>, kMaxAxis + 1> columns_{};
  std::vector<uint32_t> starts_;
};

// Words as loaded from memory: separator words removed, each run of ordinary words one piece.
struct SplitWords {
  std::vector<int32_t> values;
  std::vector<uint32_t> piece_starts;
};
SplitWords split_pieces(std::span<const uint32_t> words, bool reversed = false);

// Index of the axis as a name: x y z a b c u v w, then axis10..axis15.
std::string axis_name(int axis);

// A register slot: curves are shared between kernels' snapshots and copied on the first write.
class CurveSlot {
 public:
  const Curve& get() const { return curve_ ? *curve_ : empty(); }
  // Writable access; copies the curve first when someone else may hold it.
  Curve& edit();
  void assign(Curve curve);
  // Shares the source's curve; neither side may write it in place afterwards.
  void share_from(CurveSlot& source);
  void clear() { curve_.reset(), exclusive_ = false; }

  static const Curve& empty();

 private:
  std::shared_ptr<Curve> curve_;
  bool exclusive_ = false;  // only this slot has ever held curve_, so writing in place is safe
};

}  // namespace vepro::periph
