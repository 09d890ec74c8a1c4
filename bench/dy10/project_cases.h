// The base curves of the project's five cases (cases/ library) as ΔY10 benchmark trajectories, one axis per column.
#pragma once

#include "cases/finishing.h"
#include "cases/pocketing.h"
#include "drawing/svg_import.h"
#include "trajectories.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace vepro::dy10::bench {

// The columns `names` of the case's table `table` (as vepro_gen_cases writes it) as one trajectory.
inline Trajectory case_columns(const cases::CaseData& data, const std::string& table, const std::string& label,
                               const std::vector<std::string>& names) {
  for (const cases::CaseTable& t : data.tables) {
    if (t.name != table) continue;
    Trajectory trajectory{label, {}};
    for (const std::string& name : names) {
      const auto column = std::find(t.header.begin(), t.header.end(), name);
      if (column == t.header.end()) throw std::runtime_error(data.name + "/" + table + ": no column " + name);
      std::vector<int64_t> axis;
      for (const auto& row : t.rows) axis.push_back(row[static_cast<std::size_t>(column - t.header.begin())]);
      trajectory.axes.push_back(std::move(axis));
    }
    return trajectory;
  }
  throw std::runtime_error(data.name + ": no table " + table);
}

// Rabbit and Flower at the thesis' sampling (vepro_gen_cases' drawing sizes and steps), their X and Y as the
// VM's DDY loads them (bcur: sets back to back, a separator word between sets); Sphere, Bottle and Handset
// as their base.csv X and Z columns (1000 points per base curve, the Handset's 50 curves back to back).
inline std::vector<Trajectory> project_cases(const std::filesystem::path& drawings) {
  struct Drawing {
    const char* name;
    const char* label;
    double size_mm, step_um;
    std::vector<cases::PocketSequence> sequences;
  };
  std::vector<Trajectory> all;
  for (const Drawing& d : {Drawing{"rabbit", "Rabbit base (bcur)", 244.1, 7.47, cases::rabbit_sequences()},
                           Drawing{"flower", "Flower base (bcur)", 189.4, 6.01, cases::flower_sequences()}}) {
    const std::filesystem::path file = drawings / d.name / (std::string(d.name) + ".svg");
    std::ifstream in(file, std::ios::binary);
    if (!in) throw std::runtime_error(file.string() + ": cannot open for reading");
    std::ostringstream text;
    text << in.rdbuf();
    const auto sets = drawing::import_svg(text.str(), {d.size_mm, cases::kCountsPerMm, d.step_um});
    all.push_back(case_columns(cases::make_pocketing_case(d.name, sets, d.sequences), "bcur", d.label, {"x", "y"}));
  }
  all.push_back(case_columns(cases::make_sphere(), "base", "Sphere base", {"x", "z"}));
  all.push_back(case_columns(cases::make_bottle(), "base", "Bottle base", {"x", "z"}));
  all.push_back(case_columns(cases::make_handset(), "base", "Handset base (50 curves)", {"x", "z"}));
  return all;
}

}  // namespace vepro::dy10::bench
