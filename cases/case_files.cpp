// Writing case tables as CSV files.
#include "case_files.h"

#include <cmath>
#include <fstream>
#include <stdexcept>

namespace vepro::cases {

std::int32_t to_counts(double mm) { return static_cast<std::int32_t>(std::lround(mm * kCountsPerMm)); }

void write_case(const CaseData& data, const std::filesystem::path& folder) {
  const std::filesystem::path dir = folder / data.name;
  std::filesystem::create_directories(dir);
  for (const CaseTable& table : data.tables) {
    const std::filesystem::path file = dir / (table.name + ".csv");
    std::ofstream out(file, std::ios::binary);
    for (std::size_t c = 0; c < table.header.size(); ++c) out << (c ? "," : "") << table.header[c];
    out << '\n';
    for (const auto& row : table.rows) {
      for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << row[c];
      out << '\n';
    }
    out.close();
    if (!out) throw std::runtime_error(file.string() + ": cannot write");
  }
}

}  // namespace vepro::cases
