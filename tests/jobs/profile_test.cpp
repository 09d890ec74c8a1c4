// Profile planning and the profile job folder: the sides, the direction, lead arcs, tabs, and the stream's check.
#include "jobs/profile_job.h"
#include "tests/support/svg_drawing.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

using namespace vepro;
using namespace vepro::jobs;
namespace fs = std::filesystem;

namespace {

using test::svg_drawing;

ProfileOptions tool(double diameter, Side side, double depth = 2, double step_down = 0) {
  ProfileOptions o;
  o.tool_diameter = diameter;
  o.side = side;
  o.depth = depth;
  o.step_down = step_down;
  o.safe_z = std::numeric_limits<double>::quiet_NaN();
  return o;
}

struct Job {
  ProfilePlan plan;
  JobResult result;
  std::vector<Setpoint> stream;
};

Job run_job(const std::vector<BaseSet>& sets, const ProfileOptions& o, const std::string& name) {
  Job job;
  job.plan = plan_profile(sets, o);
  JobSettings settings;
  settings.dir = fs::path(::testing::TempDir()) / ("vepro-profile-" + name);
  settings.plots = false;
  std::ostringstream log;
  job.result = write_profile_job(job.plan, o, settings, log);
  std::ifstream in(settings.dir / "stream.csv");
  job.stream = read_setpoints(in);
  return job;
}

double signed_area2(const std::vector<CountPoint>& loop) {
  double a = 0;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const CountPoint &p = loop[i], &q = loop[(i + 1) % loop.size()];
    a += double(p.x) * q.y - double(q.x) * p.y;
  }
  return a;
}

// A 40 mm square at (0, 0)..(40, 40) mm, with a 10 mm square hole at its middle when asked.
std::vector<BaseSet> square(bool hole = false) { return svg_drawing(hole ? "M0 0H40V40H0Z M15 15H25V25H15Z" : "M0 0H40V40H0Z", 40); }

// Distance from (x, y) counts to the nearest edge of the drawing's outlines, with the side: negative inside the filled region.
double signed_distance(const std::vector<BaseSet>& sets, double x, double y) {
  const Walls walls(sets);
  const double d = walls.clearance(x, y, 1e9);
  return walls.inside(x, y) ? -d : d;
}

}  // namespace

// The tool centre runs one tool radius off the part (outside), into the window (inside) or on the line (on).
TEST(Profile, EachSidePutsTheToolCentreWhereItBelongs) {
  const auto sets = square();
  for (const auto& [side, want] : {std::pair{Side::kOutside, 3000.0}, std::pair{Side::kInside, -3000.0}, std::pair{Side::kOn, 0.0}}) {
    const ProfilePlan plan = plan_profile(sets, tool(6, side));
    ASSERT_EQ(plan.loops.size(), 1u);
    std::size_t far_off = 0;
    for (const CountPoint& p : plan.loops[0].path) {
      const double d = signed_distance(sets, p.x, p.y);
      // Straight runs are at the radius exactly; the outside corners are arcs of it; the inside corners of an
      // inside profile are the offset's corners (at the radius from both edges).
      if (std::abs(d - want) > 15) ++far_off;
    }
    EXPECT_EQ(far_off, 0u) << "side " << static_cast<int>(side);
    EXPECT_EQ(plan.walls.empty(), side == Side::kOn);
  }
}

// A hole is cut from inside (the part is kept around it), before the contour around it, so the part stays held.
TEST(Profile, AnOutsideProfileCutsTheHoleFirstAndInsideIt) {
  const auto sets = square(true);
  const ProfilePlan plan = plan_profile(sets, tool(4, Side::kOutside));
  ASSERT_EQ(plan.loops.size(), 2u);
  EXPECT_FALSE(plan.loops[0].kept_inside);  // the hole's slug is waste
  EXPECT_TRUE(plan.loops[1].kept_inside);
  for (const CountPoint& p : plan.loops[0].path) {
    ASSERT_LT(std::abs(p.x - 20000.0), 5000 - 2000 + 20);  // inside the 10 mm hole, 2 mm from its edges
    ASSERT_LT(std::abs(p.y - 20000.0), 5000 - 2000 + 20);
  }
  for (const ProfileLoop& loop : plan.loops)  // both off the part by the tool radius
    for (const CountPoint& p : loop.path) ASSERT_NEAR(signed_distance(sets, p.x, p.y), 2000, 15) << p.x << ", " << p.y;
}

// Climb with the spindle clockwise keeps the part on the right of travel: clockwise around a contour cut
// outside, counter-clockwise around a hole or an inside profile; conventional the other way.
TEST(Profile, ClimbKeepsThePartOnTheRightAndConventionalOnTheLeft) {
  const auto sets = square(true);
  for (Direction d : {Direction::kClimb, Direction::kConventional}) {
    ProfileOptions o = tool(4, Side::kOutside);
    o.direction = d;
    const ProfilePlan plan = plan_profile(sets, o);
    ASSERT_EQ(plan.loops.size(), 2u);
    const bool climb = d == Direction::kClimb;
    EXPECT_EQ(signed_area2(plan.loops[1].path) < 0, climb);  // the contour
    EXPECT_EQ(signed_area2(plan.loops[0].path) > 0, climb);  // the hole
    o.side = Side::kInside;
    const ProfilePlan window = plan_profile(square(), o);
    ASSERT_EQ(window.loops.size(), 1u);
    EXPECT_EQ(signed_area2(window.loops[0].path) > 0, climb);
    // The piece as cut runs the same way: its points at the final depth turn as the loop does.
    std::vector<CountPoint> cut;
    for (const auto& p : plan.pieces[1])
      if (p[2] == plan.levels.back()) cut.push_back({p[0], p[1]});
    ASSERT_GT(cut.size(), 100u);
    EXPECT_EQ(signed_area2(cut) < 0, climb);
  }
}

// The lead-in and lead-out are quarter arcs tangent to the loop at its start, on the waste side: the piece
// starts R·√2 from the lead point, off the part, and ends there too, mirrored along the tangent.
TEST(Profile, LeadArcsMeetTheLoopTangentiallyOnTheWasteSide) {
  const auto sets = square();
  for (Side side : {Side::kOutside, Side::kInside}) {
    ProfileOptions o = tool(6, side);
    o.lead_radius = 4;
    const ProfilePlan plan = plan_profile(sets, o);
    ASSERT_EQ(plan.loops.size(), 1u);
    const ProfileLoop& loop = plan.loops[0];
    ASSERT_NEAR(loop.lead_radius, 4000, 1);
    const auto& piece = plan.pieces[0];
    const CountPoint q0 = loop.path[0];
    const double start = std::hypot(piece.front()[0] - double(q0.x), piece.front()[1] - double(q0.y));
    const double end = std::hypot(piece.back()[0] - double(q0.x), piece.back()[1] - double(q0.y));
    EXPECT_NEAR(start, 4000 * std::sqrt(2.0), 5);
    EXPECT_NEAR(end, 4000 * std::sqrt(2.0), 5);
    // On the waste side: farther from the part than the loop (outside), deeper in the window (inside).
    for (const auto& p : {piece.front(), piece.back()}) {
      const double d = signed_distance(sets, p[0], p[1]);
      if (side == Side::kOutside) EXPECT_GT(d, 3000 + 3000);
      else EXPECT_LT(d, -3000 - 3000);
    }
    // Tangent: the arc's last point before the loop lies (nearly) on the loop's line through q0.
    const CountPoint q1 = loop.path[1];
    const double tx = q1.x - double(q0.x), ty = q1.y - double(q0.y), tl = std::hypot(tx, ty);
    std::size_t at = 0;
    while (at < piece.size() && !(piece[at][0] == q0.x && piece[at][1] == q0.y)) ++at;
    ASSERT_LT(at, piece.size());
    ASSERT_GT(at, 3u);
    const auto& b = piece[at - 1];
    const double off_line = std::abs((b[0] - double(q0.x)) * ty - (b[1] - double(q0.y)) * tx) / tl;
    const double back = std::hypot(b[0] - double(q0.x), b[1] - double(q0.y));
    EXPECT_LT(off_line, 0.1 * back + 2);
    EXPECT_LT((b[0] - double(q0.x)) * tx + (b[1] - double(q0.y)) * ty, 0);  // it arrives along the direction of travel
  }
}

// Tabs: on the levels above their top the loop is cut at the level; below it the tool rises over each tab, so
// the last level has exactly `tabs` raised runs, each standing at the tab's top over the tab's width.
TEST(Profile, TabsStandOnTheLastLevelsOnly) {
  const auto sets = square();
  ProfileOptions o = tool(4, Side::kOutside, 3, 1);
  o.tabs = 4;
  o.tab_height = 1.5;
  o.tab_width = 3;
  const ProfilePlan plan = plan_profile(sets, o);
  ASSERT_EQ(plan.levels.size(), 3u);
  ASSERT_EQ(plan.loops[0].tab_centres.size(), 4u);
  EXPECT_EQ(plan.tab_z, -1500);
  const auto& piece = plan.pieces[0];
  // The last level: where the tool rises above it are the tabs. It runs a whole lap and on to the lead point, so
  // some tabs are passed twice: the rises start at four distinct places.
  std::vector<std::array<std::int32_t, 3>> rises;
  std::size_t at_tab_top = 0;
  bool raised = false, reached_bottom = false;
  for (const auto& p : piece) {
    if (p[2] == plan.levels.back()) reached_bottom = true;
    if (!reached_bottom) continue;
    const bool up = p[2] > plan.levels.back();
    if (up && !raised && std::none_of(rises.begin(), rises.end(), [&](const auto& r) { return std::hypot(r[0] - p[0], r[1] - p[1]) < 1000; }))
      rises.push_back(p);
    raised = up;
    if (p[2] == plan.tab_z) ++at_tab_top;
    EXPECT_LE(p[2], plan.tab_z);  // never above the tab top once at the last level
  }
  EXPECT_EQ(rises.size(), 4u);
  // Each tab's flat run is tab width + tool diameter (7 mm), sampled every 0.1 mm.
  EXPECT_GT(at_tab_top, 4u * 60);
  // Level 1 (−1 mm) is above the tab top: the tool never rises during its lap.
  std::size_t lap_one_rises = 0;
  for (std::size_t i = 1; i < piece.size(); ++i)
    if (piece[i - 1][2] == plan.levels[0] && piece[i][2] > plan.levels[0]) ++lap_one_rises;
  EXPECT_EQ(lap_one_rises, 0u);
  // The tabs are off the square's corners: evenly spaced from the middle of a side they would sit on the rounded
  // corners of the loop, so they are moved onto the straight sides (x or y at −2 or 42 mm, the other within the square).
  for (const auto& p : piece)
    if (p[2] == plan.tab_z) {
      const double dx = std::abs(p[0] - 20000.0), dy = std::abs(p[1] - 20000.0);
      EXPECT_TRUE((std::abs(dx - 22000) < 5 && dy <= 20000) || (std::abs(dy - 22000) < 5 && dx <= 20000)) << p[0] << ", " << p[1];
    }
}

// Tabs that do not fit the part's loop are refused; a hole's slug may come loose (a note).
TEST(Profile, TabsThatDoNotFitAreRefusedOnThePartAndNotedOnAHole) {
  ProfileOptions o = tool(4, Side::kOutside, 3);
  o.tabs = 40;
  o.tab_width = 4;
  EXPECT_THROW(plan_profile(square(), o), std::invalid_argument);
  o.tabs = 4;
  const ProfilePlan plan = plan_profile(square(true), o);  // the 10 mm hole's 6 mm loop holds no 4 tabs
  ASSERT_FALSE(plan.notes.empty());
  EXPECT_NE(plan.notes.front().find("slug comes loose"), std::string::npos) << plan.notes.front();
  EXPECT_TRUE(plan.loops[0].tab_centres.empty());
  EXPECT_EQ(plan.loops[1].tab_centres.size(), 4u);
}

TEST(Profile, BadInputIsRefusedWithTheReason) {
  auto message = [](const std::vector<BaseSet>& sets, const ProfileOptions& o) {
    try {
      plan_profile(sets, o);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("planned");
  };
  BaseSet open;
  open.points = {{0, 0}, {10000, 0}, {10000, 10000}};
  EXPECT_NE(message({open}, tool(4, Side::kOutside)).find("vepro engrave"), std::string::npos);
  EXPECT_NE(message(square(), tool(0, Side::kOutside)).find("--tool-diameter"), std::string::npos);
  EXPECT_NE(message(square(), tool(4, Side::kOutside, 0)).find("--depth"), std::string::npos);
  EXPECT_NE(message(square(), tool(50, Side::kInside)).find("too small"), std::string::npos);
  ProfileOptions tall = tool(4, Side::kOutside, 1);
  tall.tabs = 2, tall.tab_height = 1;
  EXPECT_NE(message(square(), tall).find("--tab-height"), std::string::npos);
}

// The whole job through the VM: every side with tabs and levels passes the check against its walls, with no
// plunge, starting and ending at the safe height.
TEST(Profile, JobsPassTheCheckOnEverySide) {
  for (Side side : {Side::kOutside, Side::kInside, Side::kOn})
    for (Direction d : {Direction::kClimb, Direction::kConventional}) {
      ProfileOptions o = tool(3, side, 3, 1);
      o.direction = d;
      o.tabs = side == Side::kInside ? 0 : 3;
      const std::string name = std::to_string(static_cast<int>(side)) + (d == Direction::kClimb ? "c" : "v");
      const Job job = run_job(square(true), o, name);
      EXPECT_TRUE(job.result.check.ok()) << name << ": " << job.result.check.violations.front();
      EXPECT_EQ(job.result.check.plunges, 0u) << name;
      EXPECT_EQ(job.result.check.retracts, 2u) << name;  // one per loop
      EXPECT_GE(job.stream.front().z, 5000);
      EXPECT_GE(job.stream.back().z, 5000);
      const auto lowest = std::min_element(job.stream.begin(), job.stream.end(), [](const Setpoint& a, const Setpoint& b) { return a.z < b.z; });
      EXPECT_EQ(lowest->z, -3000) << name;
    }
}

// Public icons cut out with tabs: the job passes its check.
TEST(Profile, PublicIconsBecomeSafeJobs) {
  const fs::path corpus = fs::path(VEPRO_CORPUS_DIR) / "mdi_svg" / "svg";
  ASSERT_TRUE(fs::is_directory(corpus)) << corpus << " is missing: run scripts/fetch-corpus.sh";
  for (const char* icon : {"rabbit", "cog", "key", "puzzle", "anchor"}) {
    std::ifstream in(corpus / (std::string(icon) + ".svg"));
    ASSERT_TRUE(in) << icon;
    std::ostringstream text;
    text << in.rdbuf();
    drawing::ImportOptions import;
    import.size_mm = 60;
    import.counts_per_mm = 1000;
    import.step_um = 100;
    ProfileOptions o = tool(2, Side::kOutside, 2, 1);
    o.tabs = 2;
    const Job job = run_job(drawing::import_svg(text.str(), import), o, icon);
    EXPECT_TRUE(job.result.check.ok()) << icon << ": " << job.result.check.violations.front();
    EXPECT_EQ(job.result.check.plunges, 0u) << icon;
    EXPECT_GT(job.result.check.cutting_mm, 100) << icon;
  }
}
