// Clusters of overlapping bounding boxes by a sweep in x with union-find, then one Clipper union per cluster.
#include "region_union.h"

#include <algorithm>
#include <numeric>

namespace vepro::drawing {
namespace {

namespace cl = ClipperLib;

struct Box {
  cl::cInt min_x, min_y, max_x, max_y;
};

std::size_t find(std::vector<std::size_t>& parent, std::size_t i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

void add_outer(const cl::PolyNode& outer, cl::Paths& out) {
  out.push_back(outer.Contour);
  for (const cl::PolyNode* hole : outer.Childs) out.push_back(hole->Contour);
  for (const cl::PolyNode* hole : outer.Childs)
    for (const cl::PolyNode* inner : hole->Childs) add_outer(*inner, out);
}

}  // namespace

cl::Paths union_nonzero(const cl::Paths& paths, bool preserve_collinear, cl::cInt margin) {
  std::vector<Box> boxes;
  std::vector<std::size_t> used;  // paths that can enclose area
  for (std::size_t i = 0; i < paths.size(); ++i) {
    if (paths[i].size() < 3) continue;
    Box b{paths[i][0].X, paths[i][0].Y, paths[i][0].X, paths[i][0].Y};
    for (const cl::IntPoint& p : paths[i]) b = {std::min(b.min_x, p.X), std::min(b.min_y, p.Y), std::max(b.max_x, p.X), std::max(b.max_y, p.Y)};
    boxes.push_back({b.min_x - margin, b.min_y - margin, b.max_x + margin, b.max_y + margin});
    used.push_back(i);
  }
  std::vector<std::size_t> parent(boxes.size()), by_x(boxes.size());
  std::iota(parent.begin(), parent.end(), 0);
  std::iota(by_x.begin(), by_x.end(), 0);
  std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) { return boxes[a].min_x < boxes[b].min_x; });
  std::vector<std::size_t> active;  // boxes whose x range still reaches the sweep
  for (std::size_t i : by_x) {
    std::erase_if(active, [&](std::size_t j) { return boxes[j].max_x < boxes[i].min_x; });
    for (std::size_t j : active)
      if (boxes[j].min_y <= boxes[i].max_y && boxes[i].min_y <= boxes[j].max_y) parent[find(parent, j)] = find(parent, i);
    active.push_back(i);
  }
  std::vector<std::vector<std::size_t>> clusters;
  std::vector<std::size_t> cluster_of(boxes.size(), SIZE_MAX);
  for (std::size_t i = 0; i < boxes.size(); ++i) {  // in path order, so clusters come in order of their first path
    std::size_t& c = cluster_of[find(parent, i)];
    if (c == SIZE_MAX) c = clusters.size(), clusters.emplace_back();
    clusters[c].push_back(used[i]);
  }
  cl::Paths out;
  for (const auto& cluster : clusters) {
    cl::Clipper clipper;
    clipper.PreserveCollinear(preserve_collinear);
    for (std::size_t i : cluster) clipper.AddPath(paths[i], cl::ptSubject, true);
    cl::PolyTree tree;
    clipper.Execute(cl::ctUnion, tree, cl::pftNonZero, cl::pftNonZero);
    for (const cl::PolyNode* outer : tree.Childs) add_outer(*outer, out);
  }
  return out;
}

}  // namespace vepro::drawing
