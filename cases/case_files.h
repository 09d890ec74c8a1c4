// A case's data as named integer CSV tables, and writing them into <folder>/<case>/<table>.csv.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vepro::cases {

// Encoder counts per millimetre of every generated case: 1 count = 1 µm, as in the thesis (§5.2.1).
constexpr double kCountsPerMm = 1000;

struct CaseTable {
  std::string name;                 // file name without .csv
  std::vector<std::string> header;  // column names
  std::vector<std::vector<std::int64_t>> rows;
};

struct CaseData {
  std::string name;  // folder name: rabbit, flower, sphere, bottle, handset
  std::vector<CaseTable> tables;
};

// Writes every table as <folder>/<case>/<table>.csv; throws std::runtime_error naming the file on failure.
void write_case(const CaseData& data, const std::filesystem::path& folder);

std::int32_t to_counts(double mm);

}  // namespace vepro::cases
