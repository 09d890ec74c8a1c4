// After the last statement: fixes up forward labels, checks the layout, builds memory segments, writes the listing.
#include "assembler/passes.h"

namespace vepro::assembler::pass {

void Assembler::finish() {
  if (program_.code.empty()) {
    if (error_count_ == 0) report_file_error(files_[0].name, "the program has no instructions");
    return;
  }
  for (uint32_t s : pending_labels_) symbols_[s].value = address();
  for (const auto& [kernel, statement] : pending_blocks_) error(statement, statements_[statement].mnemonic_column, "block " + std::to_string(kernel) + " has no instructions");
  if (open_block_) warning(open_block_statement_, statements_[open_block_statement_].mnemonic_column, "block " + std::to_string(open_block_) + " has no END " + std::to_string(open_block_));
  if (!last_ends_flow_)
    warning(last_instruction_, statements_[last_instruction_].mnemonic_column,
            "execution can run past the end of the code after this " + std::string(statements_[last_instruction_].mnemonic()) + ": end the program with END (or JMP, RTS, END k)");
  if (entry_statement_ == kNone) program_.entry = program_.code_origin;
  for (const Fixup& f : fixups_) {
    const uint32_t target = symbols_[f.symbol].value;
    if (f.word == kEntryFixup) program_.entry = target;
    else program_.code[f.word] = target;
  }
  if (entry_statement_ != kNone) {
    const uint64_t e = program_.entry;
    if (e < program_.code_origin || e >= program_.code_end() || !instruction_start_[(e - program_.code_origin) / 4] || e % 4)
      error(entry_statement_, statements_[entry_statement_].mnemonic_column, "ENTRY " + hex(e) + " is not the address of an instruction");
  }
  std::sort(program_.blocks.begin(), program_.blocks.end(), [](const auto& a, const auto& b) { return a.kernel < b.kernel; });
  check_layout();
  build_memory();
  for (Symbol& s : symbols_) {
    if (s.kind != object::SymbolKind::label && s.state != Symbol::State::done) continue;  // its error is reported
    const Statement& st = statements_[s.statement];
    const std::string near = st.bare_label ? detail::nearest_keyword(s.name) : std::string();
    const std::string mean = near.empty() ? near : " (did you mean " + near + "?)";
    if (st.bare_label && !s.used)  // a lone word no one jumps to is far more likely a mistyped mnemonic (SOEE)
      error(s.statement, st.label_column, "unknown mnemonic '" + std::string(s.name) + "'" + mean + "; as a label it is never used (a label alone on its line takes a colon: " + std::string(s.name) + ":)");
    else if (!near.empty())
      warning(s.statement, st.label_column, "label '" + std::string(s.name) + "' without a colon looks like a mistyped mnemonic" + mean);
    else if (!s.used && !s.block_label) warning(s.statement, st.label_column, std::string(s.kind == object::SymbolKind::label ? "label" : s.kind == object::SymbolKind::equ ? "EQU name" : "DEF name") + " '" + std::string(s.name) + "' is never used");
    program_.symbols.push_back({std::string(s.name), s.kind, s.value});
  }
  std::sort(program_.symbols.begin(), program_.symbols.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  canonical_files();
}

void Assembler::build_memory() {
  std::vector<uint32_t> order(data_.size());
  for (uint32_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return data_[a].address < data_[b].address; });
  uint64_t reach = 0;
  uint32_t reach_item = kNone;
  for (uint32_t k : order) {
    const DataItem& d = data_[k];
    const uint64_t end = d.address + 4ull * d.words.size();
    const uint32_t column = statements_[d.statement].mnemonic_column;
    if (reach_item != kNone && d.address < reach) {
      const DataItem& other = data_[reach_item];
      error(d.statement, column, "data " + hex(d.address) + ".." + hex(end - 1) + " overlaps the data placed at " + where(other.statement) + " (" + hex(other.address) + ".." + hex(reach - 1) + ")");
      continue;
    }
    if (d.address < program_.code_end() && end > program_.code_origin) {
      error(d.statement, column, "data " + hex(d.address) + ".." + hex(end - 1) + " overlaps the code " + hex(program_.code_origin) + ".." + hex(program_.code_end() - 1));
      continue;
    }
    if (!program_.memory.empty() && d.address == reach) {
      auto& words = program_.memory.back().words;
      words.insert(words.end(), d.words.begin(), d.words.end());
    } else {
      program_.memory.push_back({d.address, d.words});
    }
    reach = end;
    reach_item = k;
  }
}

void Assembler::canonical_files() {
  std::vector<uint32_t> renumber(program_.files.size(), kNone);
  std::vector<std::string> files;
  for (object::LineEntry& e : program_.lines) {
    if (renumber[e.file] == kNone) {
      renumber[e.file] = static_cast<uint32_t>(files.size());
      files.push_back(program_.files[e.file]);
    }
    e.file = renumber[e.file];
  }
  program_.files = std::move(files);
}

std::string Assembler::listing() const {
  std::string out;
  char buf[16];
  auto words_column = [&](uint32_t address, const uint32_t* words, size_t n, std::string_view source) {
    std::snprintf(buf, sizeof buf, "%08X ", address);
    out += buf;
    for (size_t k = 0; k < n; ++k) {
      std::snprintf(buf, sizeof buf, " %08X", words[k]);
      out += buf;
    }
    out.append(9 * (isa::kMaxOperands + 1 - n) + 2, ' ');
    out += source;
    out += '\n';
  };
  for (size_t k = 0; k < statements_.size() && k < placed_.size(); ++k) {
    const Statement& st = statements_[k];
    const Placed& p = placed_[k];
    std::string_view source = st.text();
    bool printed = false;
    for (uint32_t w = p.code_begin; w < p.code_end;) {
      auto in = isa::decode(program_.code, w);
      const size_t n = in ? in->size() : p.code_end - w;
      words_column(program_.code_origin + 4 * w, &program_.code[w], n, printed ? std::string_view() : source);
      printed = true;
      w += static_cast<uint32_t>(n);
    }
    if (p.data != kNone) {
      const DataItem& d = data_[p.data];
      for (size_t w = 0; w < d.words.size(); w += isa::kMaxOperands + 1) {
        words_column(d.address + 4 * static_cast<uint32_t>(w), &d.words[w], std::min<size_t>(isa::kMaxOperands + 1, d.words.size() - w), printed ? std::string_view() : source);
        printed = true;
      }
    }
    if (!printed) {
      out.append(9 + 9 * (isa::kMaxOperands + 1) + 2, ' ');
      out += source;
      out += '\n';
    }
  }
  return out;
}

}  // namespace vepro::assembler::pass
