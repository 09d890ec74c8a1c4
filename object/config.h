// The one rule for which declarations (DIM, WOR, NCR, SCZ, ...) a program may have: the VM refuses a program
// that breaks it and the assembler reports each problem at its declaration, so the two cannot disagree.
#pragma once

#include "object/program.h"

#include <string>
#include <vector>

namespace vepro::object {

// The declaration a problem is reported at (the order of Config's fields).
enum class Declaration { dim, dio, fpl, ncr, sil, wor, sfz, scz, slk, sra, smt, shx };  // in the directives' order

struct ConfigProblem {
  Declaration at;
  std::string message;  // names the declaration and why, e.g. "SCZ declares a clearance plane in Z, but DIM 2 has no Z axis"
};

// Every problem of `c`, in the order of Config's fields; empty when the VM can run a program declaring it.
std::vector<ConfigProblem> config_problems(const Config& c);

}  // namespace vepro::object
