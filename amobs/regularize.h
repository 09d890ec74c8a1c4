// Closed base sets that touch or overlap themselves or each other, rebuilt as the boundary of their even-odd region.
#pragma once

#include "amobs.h"

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

namespace vepro::amobs::detail {

struct Ring {
  std::vector<Point> points;  // material on the left (outer boundaries counter-clockwise, holes clockwise)
  std::size_t source;         // the input set (index into the span given) its first edge came from
};

// The edges of the closed sets (each point sequence a cycle of at least three points) are cut where they cross,
// touch or overlap, pieces covered an even number of times cancel (even-odd), the rest are oriented with the
// material on their left and linked, taking the sharpest left turn at a vertex that several boundaries share,
// into rings that neither cross nor touch themselves (cut at repeated vertices) and meet others only at
// vertices. nullopt when no two edges touch or overlap (proper crossings only): the sets then stay as they
// are, since the offset engine resolves proper crossings itself.
// `retraced` gets the pieces that cancelled within one set (a set running back over its own edge): they bound
// no region, but the offset engine keeps them as slots, as it kept every base edge before.
struct Regularized {
  std::vector<Ring> rings;
  struct Stretch {
    Point a, b;
    std::size_t source;
  };
  std::vector<Stretch> retraced;
};
std::optional<Regularized> regularized(const std::vector<const std::vector<Point>*>& sets);
// Whether regularized() would rebuild the sets (some edges touch or overlap), without rebuilding them.
bool in_contact(const std::vector<const std::vector<Point>*>& sets);

}  // namespace vepro::amobs::detail
