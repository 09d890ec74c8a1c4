// `vepro offset`: AMOBS curve offsets of base sets read from CSV, written as CSV, SVG and an e(j) report.
#include "command.h"
#include "file_error.h"
#include "file_options.h"
#include "number_option.h"
#include "output_file.h"

#include "amobs/amobs.h"
#include "amobs/svg.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace vepro::cli {
namespace {

struct OffsetOptions {
  std::string input, output, plot;
  std::vector<double> radii;
  bool report = false;
  bool closed = false;
  double tolerance = 1.0;
  int grid = 256;
};

// An error already phrased as "<file>[:line]: <what>".
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

double parse_number(const std::string& field, const std::string& where, const char* name) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(field, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  while (used < field.size() && std::isspace(static_cast<unsigned char>(field[used]))) ++used;
  if (used == 0 || used != field.size() || !std::isfinite(value))
    throw InputError(where + ": " + name + " '" + field + "' is not a finite number");
  return value;
}

// CSV with header `set,x,y`; rows of one set in order; a set whose last point repeats its first is closed.
std::vector<amobs::Polyline> read_base_sets(const OffsetOptions& o) {
  std::string why = unreadable_reason(o.input);
  std::ifstream in;
  if (why.empty()) in.open(o.input);
  if (why.empty() && !in) why = errno_text();
  if (!why.empty()) throw InputError(o.input + ": cannot open for reading: " + why);
  std::string line;
  std::size_t number = 0;
  auto strip = [](std::string s) {
    if (!s.empty() && s.back() == '\r') s.pop_back();
    return s;
  };
  if (!std::getline(in, line)) throw InputError(o.input + ":1: empty file, expected the header 'set,x,y'");
  ++number;
  line = strip(line);
  if (line.rfind("\xEF\xBB\xBF", 0) == 0) line.erase(0, 3);
  if (line != "set,x,y") throw InputError(o.input + ":1: header is '" + line + "', expected 'set,x,y'");

  std::map<long long, amobs::Polyline> sets;
  while (std::getline(in, line)) {
    ++number;
    line = strip(line);
    const std::string where = o.input + ":" + std::to_string(number);
    if (line.find_first_not_of(" \t") == std::string::npos) continue;
    std::vector<std::string> fields;
    std::stringstream row(line);
    for (std::string f; std::getline(row, f, ',');) fields.push_back(f);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    if (fields.size() != 3)
      throw InputError(where + ": expected 3 fields set,x,y, got " + std::to_string(fields.size()));
    const double set = parse_number(fields[0], where, "set");
    if (set < 0 || set != std::floor(set) || set > 1e9)
      throw InputError(where + ": set '" + fields[0] + "' is not a base set index (0, 1, 2, ...)");
    sets[static_cast<long long>(set)].points.push_back(
        {parse_number(fields[1], where, "x"), parse_number(fields[2], where, "y")});
  }
  if (in.bad()) throw InputError(o.input + ": read error");
  if (sets.empty()) throw InputError(o.input + ": no points after the header");
  std::vector<amobs::Polyline> out;
  for (auto& [index, set] : sets) {
    const auto& p = set.points;
    set.closed = o.closed || (p.size() > 1 && p.front().x == p.back().x && p.front().y == p.back().y);
    out.push_back(std::move(set));
  }
  return out;
}

void write_curves(std::ostream& out, double radius, const std::vector<amobs::Polyline>& curves) {
  char buf[128];
  for (std::size_t c = 0; c < curves.size(); ++c) {
    const auto& pts = curves[c].points;
    // A closed curve repeats its first point at the end, the same rule as the input.
    const std::size_t rows = pts.size() + (curves[c].closed && !pts.empty() ? 1 : 0);
    for (std::size_t i = 0; i < rows; ++i) {
      const amobs::Point p = pts[i % pts.size()];
      std::snprintf(buf, sizeof buf, "%.17g,%zu,%.3f,%.3f\n", radius, c, p.x, p.y);
      out << buf;
    }
  }
}

int run(const OffsetOptions& o) {
  try {
    const std::vector<amobs::Polyline> base = read_base_sets(o);
    const amobs::Options options{.tolerance = o.tolerance, .grid = o.grid};
    // Without -o (or with "-") the CSV is standard output, so the report goes to standard error.
    const bool to_stdout = o.output.empty() || is_stdout(o.output);
    std::ofstream file;
    if (!to_stdout) {
      file.open(o.output);
      if (!file) throw InputError(o.output + ": cannot open for writing: " + errno_text());
    }
    std::ostream& csv = to_stdout ? std::cout : file;
    std::ostream& report = to_stdout ? std::cerr : std::cout;
    csv << "radius,curve,x,y\n";
    std::vector<amobs::OffsetFamily> families;
    for (double r : o.radii) {
      const auto start = std::chrono::steady_clock::now();
      std::vector<amobs::Polyline> curves;
      try {
        curves = amobs::offset(base, r, options);
      } catch (const std::invalid_argument& e) {
        throw InputError(o.input + ": " + e.what());
      }
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      write_curves(csv, r, curves);
      if (o.report) {
        const amobs::Accuracy a = amobs::accuracy(base, curves, r, options);
        std::size_t closed = 0;
        for (const auto& c : curves) closed += c.closed;
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "r=%g curves=%zu closed=%zu points=%zu e(j): min=%.3f max=%.3f mean=%.3f std=%.3f time=%.2f ms\n",
                      r, curves.size(), closed, a.points, a.min, a.max, a.mean, a.stddev, ms);
        report << buf;
      }
      if (!o.plot.empty()) families.push_back({r, std::move(curves)});
    }
    if (!o.plot.empty()) {
      std::ofstream svg(o.plot);
      if (!svg || !(svg << amobs::svg_plot(base, families))) throw InputError(o.plot + ": cannot write: " + errno_text());
    }
    if (!csv.flush()) throw InputError((to_stdout ? "standard output" : o.output) + ": write failed");
    return kExitOk;
  } catch (const InputError& e) {
    std::cerr << "vepro offset: error: " << e.what() << '\n';
    return kExitInputError;
  } catch (const std::exception& e) {
    std::cerr << "vepro offset: error: " << o.input << ": internal: " << e.what() << '\n';
    return kExitInternal;
  }
}

RegisterCommand reg{60, [](CLI::App& app, int& rc) {
  static OffsetOptions o;
  auto* sub = app.add_subcommand("offset", "AMOBS curve offsets of base sets (CSV set,x,y in counts)");
  add_input(*sub, "base", o.input, "input CSV with header set,x,y")->required();
  add_number_list(*sub, "--radius,-r", o.radii, "offset distance(s); > 0 outside, < 0 inside", real(-1e7, 1e7, "counts"))->required();
  add_output(*sub, "-o,--output", o.output, "output CSV radius,curve,x,y (default, or -: standard output; the report then goes to standard error)");
  add_output(*sub, "--plot", o.plot, "write an SVG plot of the base sets and all offsets");
  sub->add_flag("--report", o.report, "print e(j) (3-25) min/max/mean/std and the run time per radius");
  sub->add_flag("--closed", o.closed, "treat every set as closed (default: closed when its last point repeats the first)");
  add_number(*sub, "--tolerance", o.tolerance, "\u03b5 (arc chords, interference margin)", real(0.001, 1e6, "counts"));
  add_number(*sub, "--grid", o.grid, "at most N cells per side of the ray-cast grid hash (about sqrt(base points) are used)", whole(1, 65536));
  sub->callback([&rc] { rc = run(o); });
}};

}  // namespace
}  // namespace vepro::cli
