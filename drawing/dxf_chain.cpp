// Chaining: a hash of the open pieces' ends on a grid of the tolerance's size finds each end's neighbours in
// constant time, so a drawing of many loose LINEs chains in linear time.
#include "dxf_chain.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>

namespace vepro::drawing {
namespace {

double distance(Vec2 a, Vec2 b) { return std::hypot(a.x - b.x, a.y - b.y); }

class Ends {
 public:
  Ends(const std::vector<DxfPiece>& pieces, const std::vector<std::size_t>& open, double tolerance)
      : pieces_(pieces), cell_(tolerance > 0 ? tolerance : 1e-9), tolerance_(tolerance) {
    for (std::size_t i : open) {
      add(pieces[i].line.front(), i, false);
      add(pieces[i].line.back(), i, true);
    }
  }

  // The free piece end nearest to p within the tolerance: (piece, is its back end); piece npos when none.
  std::pair<std::size_t, bool> nearest(Vec2 p, const std::vector<bool>& used) const {
    std::pair<std::size_t, bool> best{npos, false};
    double best_distance = tolerance_;
    const std::int64_t cx = cell(p.x), cy = cell(p.y);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto found = grid_.find(key(cx + dx, cy + dy));
        if (found == grid_.end()) continue;
        for (const auto& [piece, back] : found->second) {
          if (used[piece]) continue;
          const double d = distance(p, back ? pieces_[piece].line.back() : pieces_[piece].line.front());
          if (d <= best_distance) best_distance = d, best = {piece, back};
        }
      }
    return best;
  }

  static constexpr std::size_t npos = static_cast<std::size_t>(-1);

 private:
  std::int64_t cell(double v) const { return static_cast<std::int64_t>(std::floor(v / cell_)); }
  static std::uint64_t key(std::int64_t x, std::int64_t y) {
    return static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ull ^ static_cast<std::uint64_t>(y);
  }
  void add(Vec2 p, std::size_t piece, bool back) { grid_[key(cell(p.x), cell(p.y))].push_back({piece, back}); }

  const std::vector<DxfPiece>& pieces_;
  double cell_, tolerance_;
  std::unordered_map<std::uint64_t, std::vector<std::pair<std::size_t, bool>>> grid_;
};

void append(DxfChain& chain, const DxfPiece& piece, bool reversed) {
  Polyline line = piece.line;
  if (reversed) std::reverse(line.begin(), line.end());
  chain.line.insert(chain.line.end(), line.begin() + 1, line.end());  // its first point lies on the chain's end
  chain.sources.push_back(piece.source);
}

// Extends the chain at its back as far as free ends continue it; true when it came back to its start.
bool extend(DxfChain& chain, const std::vector<DxfPiece>& pieces, const Ends& ends, std::vector<bool>& used, double tolerance) {
  while (true) {
    if (chain.line.size() > 2 && distance(chain.line.back(), chain.line.front()) <= tolerance) return true;
    const auto [next, back] = ends.nearest(chain.line.back(), used);
    if (next == Ends::npos) return false;
    used[next] = true;
    append(chain, pieces[next], back);
  }
}

}  // namespace

std::vector<DxfChain> chain_pieces(std::vector<DxfPiece> pieces, double tolerance) {
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < pieces.size(); ++i)
    if (!pieces[i].closed) open.push_back(i);
  const Ends ends(pieces, open, tolerance);
  std::vector<bool> used(pieces.size(), false);
  std::vector<DxfChain> chains;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    if (used[i]) continue;
    used[i] = true;
    DxfChain chain{pieces[i].line, pieces[i].closed, {pieces[i].source}};
    if (!chain.closed) {
      chain.closed = extend(chain, pieces, ends, used, tolerance);
      if (!chain.closed) {  // then from its start the other way
        std::reverse(chain.line.begin(), chain.line.end());
        std::reverse(chain.sources.begin(), chain.sources.end());
        chain.closed = extend(chain, pieces, ends, used, tolerance);
        std::reverse(chain.line.begin(), chain.line.end());
        std::reverse(chain.sources.begin(), chain.sources.end());
      }
      if (chain.closed) chain.line.pop_back();  // its last point meets the first: the gap closes there
    }
    chains.push_back(std::move(chain));
  }
  return chains;
}

}  // namespace vepro::drawing
