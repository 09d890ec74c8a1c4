// SVG path data parser: the grammar of SVG 1.1 §8.3.9 and the arc conversion of appendix F.6.5/F.6.6.
#include "svg_path.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <cstring>
#include <numbers>
#include <optional>

namespace vepro::drawing {
namespace {

constexpr double kMaxMagnitude = 1e12;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f'; }
bool is_command(char c) { return std::strchr("MmLlHhVvCcSsQqTtAaZz", c) != nullptr && c != '\0'; }

class Parser {
 public:
  explicit Parser(std::string_view d) : d_(d) {}

  std::vector<Subpath> parse() {
    skip_space();
    if (at_end()) return {};
    if (d_[pos_] != 'M' && d_[pos_] != 'm') fail("path data must start with a moveto (M or m)");
    while (true) {
      skip_space();
      if (at_end()) break;
      const char command = d_[pos_];
      if (!is_command(command)) fail(std::string("expected a path command, found '") + command + "'");
      ++pos_;
      run_command(command);
    }
    finish_subpath();
    return std::move(subpaths_);
  }

 private:
  [[noreturn]] void fail(const std::string& what) const { throw PathSyntaxError(pos_, what); }
  bool at_end() const { return pos_ >= d_.size(); }
  void skip_space() {
    while (!at_end() && is_space(d_[pos_])) ++pos_;
  }
  void skip_separator() {
    skip_space();
    if (!at_end() && d_[pos_] == ',') {
      ++pos_;
      skip_space();
    }
  }
  // True when another argument group follows (an implicit repetition of the command).
  bool number_follows() {
    skip_space();
    if (at_end()) return false;
    const char c = d_[pos_];
    return std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '+' || c == '.' || c == ',';
  }

  double number() {
    skip_separator();
    const std::size_t start = pos_;
    std::size_t i = pos_;
    if (i < d_.size() && (d_[i] == '+' || d_[i] == '-')) ++i;
    const std::size_t mantissa = i;
    while (i < d_.size() && std::isdigit(static_cast<unsigned char>(d_[i]))) ++i;
    if (i < d_.size() && d_[i] == '.') {
      ++i;
      while (i < d_.size() && std::isdigit(static_cast<unsigned char>(d_[i]))) ++i;
    }
    if (i == mantissa || (i == mantissa + 1 && d_[mantissa] == '.')) fail("expected a number");
    if (i < d_.size() && (d_[i] == 'e' || d_[i] == 'E')) {
      std::size_t e = i + 1;
      if (e < d_.size() && (d_[e] == '+' || d_[e] == '-')) ++e;
      if (e >= d_.size() || !std::isdigit(static_cast<unsigned char>(d_[e]))) {
        pos_ = e;
        fail("exponent without digits");
      }
      while (e < d_.size() && std::isdigit(static_cast<unsigned char>(d_[e]))) ++e;
      i = e;
    }
    // from_chars rejects a leading '+'.
    const std::size_t parse_from = d_[start] == '+' ? start + 1 : start;
    double value = 0;
    const auto result = std::from_chars(d_.data() + parse_from, d_.data() + i, value);
    if (result.ec != std::errc() || !std::isfinite(value) || std::fabs(value) > kMaxMagnitude)
      fail("number out of range (magnitude above 1e12)");
    pos_ = i;
    return value;
  }

  bool flag() {
    skip_separator();
    if (at_end() || (d_[pos_] != '0' && d_[pos_] != '1')) fail("expected an arc flag (0 or 1)");
    return d_[pos_++] == '1';
  }

  Vec2 point(bool relative) {
    const double x = number();
    const double y = number();
    return relative ? current_ + Vec2{x, y} : Vec2{x, y};
  }

  void add(Segment segment) {
    open_.segments.push_back(std::move(segment));
    has_subpath_ = true;
  }

  void finish_subpath() {
    if (has_subpath_ && !open_.segments.empty()) subpaths_.push_back(std::move(open_));
    open_ = Subpath{};
    has_subpath_ = false;
  }

  void start_subpath(Vec2 at, std::size_t offset) {
    finish_subpath();
    open_.offset = offset;
    start_ = current_ = at;
    has_subpath_ = true;
  }

  void run_command(char command) {
    const bool relative = std::islower(static_cast<unsigned char>(command));
    const char kind = static_cast<char>(std::toupper(static_cast<unsigned char>(command)));
    const std::size_t command_offset = pos_ - 1;
    if (kind == 'Z') {
      if (!has_subpath_) fail("closepath without a current subpath");
      if (current_.x != start_.x || current_.y != start_.y) add(LineSegment{current_, start_});
      open_.closed = true;
      current_ = start_;
      finish_subpath();
      // A command after Z other than M starts a new subpath at the same point (SVG 1.1 §8.3.3).
      open_.offset = pos_;
      has_subpath_ = true;
      last_control_.reset();
      last_kind_ = 'Z';
      return;
    }
    bool first = true;
    do {
      run_one(kind, relative, first, command_offset);
      first = false;
    } while (number_follows());
  }

  void run_one(char kind, bool relative, bool first, std::size_t command_offset) {
    std::optional<Vec2> control;  // the control point S/T may reflect next
    switch (kind) {
      case 'M': {
        const Vec2 to = point(relative);
        if (first) {
          start_subpath(to, command_offset);
        } else {  // further pairs after a moveto are implicit linetos
          add(LineSegment{current_, to});
          current_ = to;
        }
        break;
      }
      case 'L': {
        const Vec2 to = point(relative);
        add(LineSegment{current_, to});
        current_ = to;
        break;
      }
      case 'H': {
        const double x = number();
        const Vec2 to{relative ? current_.x + x : x, current_.y};
        add(LineSegment{current_, to});
        current_ = to;
        break;
      }
      case 'V': {
        const double y = number();
        const Vec2 to{current_.x, relative ? current_.y + y : y};
        add(LineSegment{current_, to});
        current_ = to;
        break;
      }
      case 'C':
      case 'S': {
        Vec2 c1;
        if (kind == 'C') {
          c1 = point(relative);
        } else {
          c1 = (last_control_ && (last_kind_ == 'C' || last_kind_ == 'S')) ? current_ + (current_ - *last_control_)
                                                                           : current_;
        }
        const Vec2 c2 = point(relative);
        const Vec2 to = point(relative);
        add(CubicSegment{current_, c1, c2, to});
        control = c2;
        current_ = to;
        break;
      }
      case 'Q':
      case 'T': {
        Vec2 c;
        if (kind == 'Q') {
          c = point(relative);
        } else {
          c = (last_control_ && (last_kind_ == 'Q' || last_kind_ == 'T')) ? current_ + (current_ - *last_control_)
                                                                          : current_;
        }
        const Vec2 to = point(relative);
        add(CubicSegment{current_, current_ + (2.0 / 3.0) * (c - current_), to + (2.0 / 3.0) * (c - to), to});
        control = c;
        current_ = to;
        break;
      }
      case 'A': {
        const double rx = number();
        const double ry = number();
        const double rotation = number();
        const bool large_arc = flag();
        const bool sweep = flag();
        const Vec2 to = point(relative);
        add_arc(rx, ry, rotation, large_arc, sweep, to);
        current_ = to;
        break;
      }
    }
    last_control_ = control;
    last_kind_ = kind;
  }

  // Endpoint to centre parameterisation, SVG 1.1 F.6.5 with the radius correction of F.6.6.
  void add_arc(double rx, double ry, double rotation_degrees, bool large_arc, bool sweep, Vec2 to) {
    const Vec2 from = current_;
    if (from.x == to.x && from.y == to.y) return;  // F.6.2: an arc to the same point is omitted
    rx = std::fabs(rx);
    ry = std::fabs(ry);
    if (rx == 0 || ry == 0) {
      add(LineSegment{from, to});
      return;
    }
    const double phi = rotation_degrees * std::numbers::pi / 180.0;
    const double cos_phi = std::cos(phi), sin_phi = std::sin(phi);
    const double hx = (from.x - to.x) / 2, hy = (from.y - to.y) / 2;
    const double x1 = cos_phi * hx + sin_phi * hy;
    const double y1 = -sin_phi * hx + cos_phi * hy;
    const double lambda = (x1 * x1) / (rx * rx) + (y1 * y1) / (ry * ry);
    if (lambda > 1) {
      rx *= std::sqrt(lambda);
      ry *= std::sqrt(lambda);
    }
    const double num = rx * rx * ry * ry - rx * rx * y1 * y1 - ry * ry * x1 * x1;
    const double den = rx * rx * y1 * y1 + ry * ry * x1 * x1;
    double coef = std::sqrt(std::max(0.0, num / den));
    if (large_arc == sweep) coef = -coef;
    const double cx1 = coef * rx * y1 / ry;
    const double cy1 = -coef * ry * x1 / rx;
    const Vec2 centre{cos_phi * cx1 - sin_phi * cy1 + (from.x + to.x) / 2,
                      sin_phi * cx1 + cos_phi * cy1 + (from.y + to.y) / 2};
    const double ux = (x1 - cx1) / rx, uy = (y1 - cy1) / ry;
    const double vx = (-x1 - cx1) / rx, vy = (-y1 - cy1) / ry;
    const double theta1 = std::atan2(uy, ux);
    double delta = std::atan2(vy, vx) - theta1;
    if (sweep && delta < 0) delta += 2 * std::numbers::pi;
    if (!sweep && delta > 0) delta -= 2 * std::numbers::pi;
    add(ArcSegment{centre, rx, ry, phi, theta1, delta});
  }

  std::string_view d_;
  std::size_t pos_ = 0;
  std::vector<Subpath> subpaths_;
  Subpath open_;
  bool has_subpath_ = false;
  Vec2 current_, start_;
  std::optional<Vec2> last_control_;
  char last_kind_ = 'M';
};

}  // namespace

std::vector<Subpath> parse_path_data(std::string_view d) { return Parser(d).parse(); }

Vec2 point_at(const Segment& segment, double t) {
  struct Visitor {
    double t;
    Vec2 operator()(const LineSegment& s) const { return s.from + t * (s.to - s.from); }
    Vec2 operator()(const CubicSegment& s) const {
      const double u = 1 - t;
      return (u * u * u) * s.p0 + (3 * u * u * t) * s.p1 + (3 * u * t * t) * s.p2 + (t * t * t) * s.p3;
    }
    Vec2 operator()(const ArcSegment& s) const {
      const double angle = s.theta1 + t * s.delta_theta;
      const double ex = s.rx * std::cos(angle), ey = s.ry * std::sin(angle);
      return {s.centre.x + std::cos(s.phi) * ex - std::sin(s.phi) * ey,
              s.centre.y + std::sin(s.phi) * ex + std::cos(s.phi) * ey};
    }
  };
  return std::visit(Visitor{t}, segment);
}

}  // namespace vepro::drawing
