// Curve registers: axes, pieces, slices, separators and copy-on-write slots.
#include "peripherals/curve.h"

#include <gtest/gtest.h>

#include "peripherals/fault.h"

using namespace vepro::periph;

namespace {
Curve xz(std::vector<int32_t> x, std::vector<int32_t> z, std::vector<uint32_t> starts = {}) {
  Curve c;
  c.set_axis(1, std::move(x), starts);
  c.set_axis(3, std::move(z), starts);
  return c;
}
FaultKind kind_of(auto&& f) {
  try {
    f();
  } catch (const FaultError& e) {
    return e.kind();
  }
  ADD_FAILURE() << "no fault";
  return FaultKind::kEngine;
}
}  // namespace

TEST(Curve, AxesAndLength) {
  Curve c = xz({1, 2, 3}, {7, 8, 9});
  EXPECT_EQ(c.axes(), 0b1010);
  EXPECT_EQ(c.dimension(), 2);
  EXPECT_EQ(c.length(), 3u);
  EXPECT_EQ(c.at(3, 2), 9);
  EXPECT_EQ(c.piece_starts(), (std::vector<uint32_t>{0}));
  EXPECT_EQ(kind_of([&] { c.axis(2); }), FaultKind::kCurve);
  EXPECT_EQ(kind_of([&] { c.at(1, 3); }), FaultKind::kCurve);
}

TEST(Curve, AxesMustAgreeInLengthAndPieces) {
  Curve c = xz({1, 2, 3}, {7, 8, 9});
  EXPECT_EQ(kind_of([&] { c.set_axis(2, {1, 2}); }), FaultKind::kCurve);
  EXPECT_EQ(kind_of([&] { c.set_axis(2, {1, 2, 3}, {0, 1}); }), FaultKind::kCurve);
  c.set_axis(1, {4, 5, 6});  // replacing an axis keeps the others
  EXPECT_EQ(c.at(1, 0), 4);
  Curve single;
  single.set_axis(2, {1, 2, 3, 4}, {0, 2});
  single.set_axis(2, {9});  // the only axis may change length
  EXPECT_EQ(single.length(), 1u);
}

TEST(Curve, SliceForwardAndReversedKeepsPieces) {
  Curve c = xz({0, 1, 2, 3, 4, 5}, {10, 11, 12, 13, 14, 15}, {0, 2, 4});
  Curve fwd = c.slice(1, 4);
  EXPECT_EQ(fwd.axis(1).size(), 4u);
  EXPECT_EQ(fwd.at(1, 0), 1);
  EXPECT_EQ(fwd.piece_starts(), (std::vector<uint32_t>{0, 1, 3}));
  Curve rev = c.slice(5, 0);
  EXPECT_EQ(rev.at(1, 0), 5);
  EXPECT_EQ(rev.at(3, 5), 10);
  EXPECT_EQ(rev.piece_starts(), (std::vector<uint32_t>{0, 2, 4}));
  EXPECT_EQ(rev.slice(5, 0), c);
  EXPECT_EQ(kind_of([&] { c.slice(0, 6); }), FaultKind::kCurve);
}

TEST(Curve, ConcatenationAppendsPieces) {
  Curve a = xz({0, 1}, {0, 1});
  Curve b = xz({5, 6, 7}, {5, 6, 7}, {0, 1});
  Curve ab = a.concatenated(b);
  EXPECT_EQ(ab.length(), 5u);
  EXPECT_EQ(ab.piece_starts(), (std::vector<uint32_t>{0, 2, 3}));
  Curve other;
  other.set_axis(2, {1});
  EXPECT_EQ(kind_of([&] { a.concatenated(other); }), FaultKind::kCurve);
  EXPECT_EQ(Curve{}.concatenated(a), a);
}

TEST(Curve, SeparatorWordsCutPieces) {
  const uint32_t sep = static_cast<uint32_t>(kPieceSeparator);
  std::vector<uint32_t> words{sep, 1, 2, sep, sep, 3, sep};
  SplitWords s = split_pieces(words);
  EXPECT_EQ(s.values, (std::vector<int32_t>{1, 2, 3}));
  EXPECT_EQ(s.piece_starts, (std::vector<uint32_t>{0, 2}));
  SplitWords r = split_pieces(words, true);
  EXPECT_EQ(r.values, (std::vector<int32_t>{3, 2, 1}));
  EXPECT_EQ(r.piece_starts, (std::vector<uint32_t>{0, 1}));
}

TEST(Curve, AxisNames) {
  EXPECT_EQ(axis_name(1), "x");
  EXPECT_EQ(axis_name(9), "w");
  EXPECT_EQ(axis_name(10), "axis10");
}

TEST(CurveSlot, CopyOnWriteAfterSharing) {
  CurveSlot a, b;
  a.edit().set_axis(1, {1, 2, 3});
  b.share_from(a);
  EXPECT_EQ(&a.get(), &b.get());
  b.edit().axis_mut(1)[0] = 99;
  EXPECT_EQ(a.get().at(1, 0), 1);
  EXPECT_EQ(b.get().at(1, 0), 99);
  a.edit().axis_mut(1)[0] = 7;  // a copies too: it cannot know b let go
  EXPECT_EQ(a.get().at(1, 0), 7);
  const Curve* before = &a.get();
  a.edit().axis_mut(1)[1] = 8;  // now exclusive: written in place
  EXPECT_EQ(&a.get(), before);
}
