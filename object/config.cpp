// The declarations' rule (config.h): ranges of each value and what declarations need of each other.
#include "object/config.h"

#include "isa/isa.h"

#include <tuple>
#include <utility>

namespace vepro::object {

std::vector<ConfigProblem> config_problems(const Config& c) {
  std::vector<ConfigProblem> out;
  const auto bad = [&](Declaration at, std::string message) { out.push_back({at, std::move(message)}); };
  if (c.dim < 1 || c.dim > isa::kMaxAxis) bad(Declaration::dim, "DIM " + std::to_string(c.dim) + " is outside 1..15");
  if (c.dio > 64) bad(Declaration::dio, "DIO " + std::to_string(c.dio) + " is outside 0..64");
  if (c.fpl > 31) bad(Declaration::fpl, "FPL " + std::to_string(c.fpl) + " is outside 0..31");
  if (c.ncr < 1 || c.ncr > isa::kCurveCount) bad(Declaration::ncr, "NCR " + std::to_string(c.ncr) + " is outside 1..1024");
  if (c.sil < 1) bad(Declaration::sil, "SIL must be at least 1 count");
  if (c.wor != isa::kWordBytes) bad(Declaration::wor, "WOR " + std::to_string(c.wor) + ": only 4-byte words are supported");
  for (auto [reg, at, name] : {std::tuple{c.sfz, Declaration::sfz, "SFZ"}, std::tuple{c.scz, Declaration::scz, "SCZ"},
                               std::tuple{c.slk, Declaration::slk, "SLK"}, std::tuple{c.sra, Declaration::sra, "SRA"},
                               std::tuple{c.smt, Declaration::smt, "SMT"}, std::tuple{c.shx, Declaration::shx, "SHX"}})
    if (reg >= isa::kStatusRegister) bad(at, std::string(name) + " R(" + std::to_string(reg) + ") is outside R(1)..R(1022)");
  if (c.scz != 0 && c.dim < 3)
    bad(Declaration::scz, "SCZ declares a clearance plane in Z, but DIM " + std::to_string(c.dim) + " has no Z axis");
  if (c.scz == 0 && c.slk != 0) bad(Declaration::slk, "SLK needs a clearance plane: declare SCZ too");
  if (c.scz == 0 && c.sra != 0) bad(Declaration::sra, "SRA needs a clearance plane: declare SCZ too");
  if (c.scz == 0 && c.smt != 0) bad(Declaration::smt, "SMT needs a clearance plane: declare SCZ too");
  if (c.scz == 0 && c.shx != 0) bad(Declaration::shx, "SHX needs a clearance plane: declare SCZ too");
  return out;
}

}  // namespace vepro::object
