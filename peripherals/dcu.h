// The DCU: turns curves into setpoints (SIL-limited linear interpolation, rapid moves, PLC words and events).
#pragma once

#include <array>
#include <cstdint>
#include <deque>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "curve.h"
#include "plc.h"
#include "setpoint.h"

namespace vepro::periph {

struct DcuConfig {
  int dim = 3;       // axes per setpoint (DIM)
  int32_t sil = 1;   // largest step of any axis between interpolated setpoints (SIL), >= 1
};

// How one OUT moves: the LI and OE flags, the safe Z of rapid moves and, with a clearance plane, safe motion
// (docs/reference/isa.md, "Safe motion"): rapids only at or above the plane, feed links, entries and retracts below it.
struct Motion {
  bool interpolate = false;        // LI
  bool output = true;              // OE: when clear nothing is emitted but the position still moves
  std::optional<int32_t> safe_z;   // absolute Z of rapid moves (axis 3); none: straight rapid moves
  std::optional<int32_t> clearance_z;  // SCZ: rapids end here on the way down; below it every move is a feed move
  int32_t link_limit = 0;          // SLK: a move to the next piece at one Z below the plane, at most this long in XY, stays down
  int32_t ramp_per_mille = 0;      // SRA: enter a closed flat piece by descending along it (counts per 1000 of travel); 0 plunges
  std::optional<int32_t> material_z;  // SMT: entries descend straight to here (just above the material) and ramp below it
  int32_t helix_radius = 0;        // SHX: |h| the helix of loops shorter than its circle; > 0 helix, < 0 not cut
};

// A helix entry into a closed loop: a circle of `radius` through the loop's first point, centred towards the
// loop's middle (its vertex mean), so that on a small loop the helix stays around the loop. The pocket planner
// checks the circle's clearance from the walls with the same function.
struct HelixCircle {
  double cx = 0, cy = 0, radius = 0;
};
HelixCircle helix_circle(std::span<const std::array<int32_t, kMaxAxis>> loop, double radius);
// How the DCU enters a closed flat loop at its Z from `top` (the Z where the straight descent ends): along the
// loop when the ramp fits (at most 100 laps, and the loop at least as long as the helix circle), else by the helix
// when SHX allows one (> 0, at most 100 laps), else not at all (the loop is not cut).
enum class EntryKind { kRamp, kHelix, kNone };
EntryKind entry_kind(std::span<const std::array<int32_t, kMaxAxis>> loop, int32_t top, int32_t ramp_per_mille, int32_t helix_radius);

// Only kernel 0 drives it. `position` is the position registers R(1..dim): missing curve axes are read from
// them and the last point is left in them.
class Dcu {
 public:
  Dcu(DcuConfig config, SetpointSink& sink, size_t block_rows = 4096);
  Dcu(const Dcu&) = delete;
  Dcu& operator=(const Dcu&) = delete;

  Plc& plc() { return plc_; }
  const DcuConfig& config() const { return config_; }

  // Every piece of the curve in order: a rapid move to its first point when the tool is elsewhere, then the
  // piece's points (interpolated under LI).
  void out(const Curve& curve, std::span<int32_t> position, const Motion& motion);
  // OUT of an empty curve: a cutting move from where the tool is to the position registers.
  void move_to(std::span<int32_t> position, const Motion& motion);
  // EVE: the value rides on the next setpoint emitted (one event per setpoint, in order).
  void event(int32_t value) { events_.push_back(value); }
  // Emits what is still pending (events on hold setpoints) and hands the last block to the sink.
  void finish(std::span<const int32_t> position);

  uint64_t setpoints() const { return emitted_; }
  // Safe motion: called for every link the tool makes at depth instead of retracting (SLK), with its two ends.
  // The pocket planner watches a dry run (OE clear) to keep only links that stay clear of the walls.
  using LinkObserver = std::function<void(std::span<const int32_t> from, std::span<const int32_t> to)>;
  void observe_links(LinkObserver observer) { on_link_ = std::move(observer); }
  // Called for every helix entry, and for every closed piece neither a ramp nor a helix may enter (not cut).
  using HelixObserver = std::function<void(const HelixCircle&)>;
  void observe_helices(HelixObserver observer) { on_helix_ = std::move(observer); }
  using SkipObserver = std::function<void(std::span<const std::array<int32_t, kMaxAxis>> loop)>;
  void observe_skips(SkipObserver observer) { on_skip_ = std::move(observer); }
  // Where the tool is, once anything has been output.
  std::optional<std::span<const int32_t>> tool_position() const;

  using Point = std::array<int32_t, kMaxAxis>;
  // The DCU's state between two instructions, for a debugger's checkpoints (the sink is the debugger's own).
  struct Snapshot {
    SetpointBlock block;
    uint32_t plc = 0;
    std::deque<int32_t> events;
    Point current{};
    bool have_current = false;
    uint64_t emitted = 0;
  };
  Snapshot save() const { return {block_, plc_.word(), events_, current_, have_current_, emitted_}; }
  void restore(const Snapshot& s) {
    block_ = s.block, events_ = s.events, current_ = s.current, have_current_ = s.have_current, emitted_ = s.emitted;
    plc_.load(s.plc);
  }

 private:
  void check_position(std::span<const int32_t> position) const;
  void start_at(std::span<const int32_t> position, bool output, const Motion& motion);
  void rapid_to(const Point& target, const Motion& motion);
  bool stays_down(const Point& target, const Motion& motion) const;
  void order_nearest_first(std::vector<std::vector<Point>>& pieces) const;
  void cut_piece(const std::vector<Point>& piece, const Motion& motion, bool flat);
  void retract_and_cross(const Point& target, const Motion& motion);
  bool enter_loop(std::span<const Point> loop, const Motion& motion);
  void ramp_to_first_point(std::span<const Point> loop, int32_t top, const Motion& motion);
  void ramp_along(std::span<const Point> loop, int32_t top, const Motion& motion);
  void helix_down(std::span<const Point> loop, const HelixCircle& helix, bool ccw, int32_t top, const Motion& motion);
  void line_to(const Point& target, const Motion& motion, uint8_t flags);
  void emit(const Point& p, uint8_t flags);
  void flush_block();

  DcuConfig config_;
  SetpointSink& sink_;
  size_t block_rows_;
  SetpointBlock block_;
  Plc plc_;
  std::deque<int32_t> events_;
  Point current_{};
  bool have_current_ = false;
  uint64_t emitted_ = 0;
  LinkObserver on_link_;
  HelixObserver on_helix_;
  SkipObserver on_skip_;
};

}  // namespace vepro::periph
