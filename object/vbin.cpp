// .vbin writer and reader as mirror pairs (dump_x / load_x), so every field written is read and checked.
#include "object/vbin.h"

#include "isa/isa.h"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstring>

namespace vepro::object {
namespace {

constexpr std::array<char, 4> kMagic = {'V', 'B', 'I', 'N'};
constexpr uint32_t kEndianProbe = 0x01020304;
constexpr std::array<std::array<char, 4>, 6> kSections = {{{'C', 'O', 'N', 'F'}, {'C', 'O', 'D', 'E'}, {'M', 'E', 'M', 'O'},
                                                           {'B', 'L', 'K', 'S'}, {'S', 'Y', 'M', 'S'}, {'L', 'I', 'N', 'E'}}};
constexpr uint32_t kMaxName = 255;
constexpr uint32_t kMaxDio = 64;
constexpr size_t kEntryOffset = 20 + 8 + 13 * 4;  // header, CONF tag and length, the thirteen config fields before it

std::string hex(uint64_t v) {
  char buf[24];
  std::snprintf(buf, sizeof buf, "0x%llX", static_cast<unsigned long long>(v));
  return buf;
}

bool is_identifier(const std::string& s) {
  if (s.empty() || s.size() > kMaxName) return false;
  auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  if (!alpha(s[0])) return false;
  for (char c : s)
    if (!alpha(c) && !(c >= '0' && c <= '9')) return false;
  return true;
}

struct Out {
  std::vector<std::byte> bytes;
  void u32(uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes.push_back(static_cast<std::byte>(v >> (8 * k)));
  }
  void raw(const char* p, size_t n) {
    for (size_t k = 0; k < n; ++k) bytes.push_back(static_cast<std::byte>(p[k]));
  }
  void text(const std::string& s) {
    u32(static_cast<uint32_t>(s.size()));
    raw(s.data(), s.size());
  }
  void patch(size_t at, uint32_t v) {
    for (int k = 0; k < 4; ++k) bytes[at + k] = static_cast<std::byte>(v >> (8 * k));
  }
};

// Reads little-endian fields inside [pos, end); any overrun or bad value throws a LoadError at its offset.
struct In {
  std::span<const std::byte> bytes;
  size_t pos = 0;
  size_t end = 0;

  [[noreturn]] void fail(size_t at, std::string reason) const { throw LoadError{at, std::move(reason)}; }
  void need(size_t n, const char* what) const {
    if (end - pos < n) fail(pos, std::string("truncated: ") + what + " needs " + std::to_string(n) + " bytes, " + std::to_string(end - pos) + " left");
  }
  uint32_t u32(const char* what) {
    need(4, what);
    uint32_t v = 0;
    for (int k = 0; k < 4; ++k) v |= std::to_integer<uint32_t>(bytes[pos + k]) << (8 * k);
    pos += 4;
    return v;
  }
  // A count of items of at least `item_bytes` each, checked against the bytes left so a lie cannot allocate.
  uint32_t count(const char* what, size_t item_bytes) {
    const size_t at = pos;
    uint32_t n = u32(what);
    if (n > (end - pos) / item_bytes) fail(at, std::string(what) + " " + std::to_string(n) + " overruns the section");
    return n;
  }
  std::string text(const char* what) {
    uint32_t n = count(what, 1);
    std::string s(reinterpret_cast<const char*>(bytes.data() + pos), n);
    pos += n;
    return s;
  }
};

void dump_header(Out& out) {
  out.raw(kMagic.data(), kMagic.size());
  out.u32(kFormatVersion);
  out.u32(isa::kWordBytes);
  out.u32(kEndianProbe);
  out.u32(kSections.size());
}

void check_header(In& in) {
  in.need(4, "magic");
  if (std::memcmp(in.bytes.data(), kMagic.data(), 4) != 0) in.fail(0, "not a .vbin file (magic is not \"VBIN\")");
  in.pos = 4;
  if (uint32_t v = in.u32("version"); v != kFormatVersion) in.fail(4, "format version " + std::to_string(v) + ", this reader knows version " + std::to_string(kFormatVersion));
  if (uint32_t w = in.u32("word size"); w != isa::kWordBytes) in.fail(8, "word size " + std::to_string(w) + ", expected 4");
  if (uint32_t e = in.u32("endianness probe"); e != kEndianProbe) in.fail(12, "endianness probe " + hex(e) + ", expected 0x1020304 (little-endian)");
  if (uint32_t n = in.u32("section count"); n != kSections.size()) in.fail(16, "section count " + std::to_string(n) + ", expected 6");
}

void dump_config(Out& out, const Program& p) {
  const Config& c = p.config;
  for (uint32_t v : {c.dim, c.dio, c.fpl, c.ncr, c.sil, c.wor, c.sfz, c.scz, c.slk, c.sra, c.smt, c.shx, p.code_origin, p.entry}) out.u32(v);
}

void load_config(In& in, Program& p) {
  Config& c = p.config;
  auto field = [&](uint32_t& v, const char* name, uint32_t lo, uint32_t hi) {
    const size_t at = in.pos;
    v = in.u32(name);
    if (v < lo || v > hi) in.fail(at, std::string(name) + " " + std::to_string(v) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
  };
  field(c.dim, "DIM", 1, isa::kMaxAxis);
  field(c.dio, "DIO", 0, kMaxDio);
  field(c.fpl, "FPL", 0, 31);
  field(c.ncr, "NCR", 1, isa::kCurveCount);
  field(c.sil, "SIL", 1, UINT32_MAX);
  field(c.wor, "WOR", 4, 4);
  field(c.sfz, "SFZ", 0, isa::kStatusRegister - 1);  // 0: none
  field(c.scz, "SCZ", 0, isa::kStatusRegister - 1);
  field(c.slk, "SLK", 0, isa::kStatusRegister - 1);
  field(c.sra, "SRA", 0, isa::kStatusRegister - 1);
  field(c.smt, "SMT", 0, isa::kStatusRegister - 1);
  field(c.shx, "SHX", 0, isa::kStatusRegister - 1);
  const size_t at = in.pos;
  p.code_origin = in.u32("code origin");
  if (p.code_origin % 4) in.fail(at, "code origin " + hex(p.code_origin) + " is not a multiple of 4");
  p.entry = in.u32("entry address");
}

void dump_code(Out& out, const Program& p) {
  out.u32(static_cast<uint32_t>(p.code.size()));
  for (uint32_t w : p.code) out.u32(w);
}

// Fills `boundaries` (one flag per code word) with where instructions start, decoding every one.
void load_code(In& in, Program& p, std::vector<bool>& boundaries) {
  const size_t at = in.pos;
  const uint32_t n = in.count("code word count", 4);
  if (n == 0) in.fail(at, "the program has no code");
  if (p.code_origin + 4ull * n > (1ull << 32)) in.fail(at, "code from " + hex(p.code_origin) + " runs past the 32-bit address space");
  const size_t first_word = in.pos;
  p.code.resize(n);
  for (uint32_t& w : p.code) w = in.u32("code word");
  boundaries.assign(n, false);
  for (size_t pc = 0; pc < n;) {
    auto decoded = isa::decode(p.code, pc);
    if (!decoded)
      in.fail(first_word + 4 * decoded.error().word_index,
              "code address " + hex(p.code_origin + 4ull * decoded.error().word_index) + ": " + decoded.error().reason);
    boundaries[pc] = true;
    pc += decoded->size();
  }
}

void dump_memory(Out& out, const Program& p) {
  out.u32(static_cast<uint32_t>(p.memory.size()));
  for (const Segment& s : p.memory) {
    out.u32(s.address);
    out.u32(static_cast<uint32_t>(s.words.size()));
    for (uint32_t w : s.words) out.u32(w);
  }
}

void load_memory(In& in, Program& p) {
  const uint32_t n = in.count("memory segment count", 8);
  p.memory.resize(n);
  uint64_t previous_end = 0;
  for (uint32_t k = 0; k < n; ++k) {
    Segment& s = p.memory[k];
    const size_t at = in.pos;
    s.address = in.u32("segment address");
    const uint32_t words = in.count("segment word count", 4);
    const uint64_t end = s.address + 4ull * words;
    const std::string name = "memory segment at " + hex(s.address);
    if (s.address % 4) in.fail(at, name + " is not word-aligned");
    if (words == 0) in.fail(at, name + " is empty");
    if (end > (1ull << 32)) in.fail(at, name + " runs past the 32-bit address space");
    if (k > 0 && s.address <= previous_end) in.fail(at, name + " overlaps, touches or precedes the previous segment (segments are sorted and merged)");
    if (s.address < p.code_end() && end > p.code_origin) in.fail(at, name + " overlaps the code " + hex(p.code_origin) + ".." + hex(p.code_end() - 1));
    previous_end = end;
    s.words.resize(words);
    for (uint32_t& w : s.words) w = in.u32("memory word");
  }
}

void dump_blocks(Out& out, const Program& p) {
  out.u32(static_cast<uint32_t>(p.blocks.size()));
  for (const Block& b : p.blocks) {
    out.u32(b.kernel);
    out.u32(b.address);
  }
}

// True when `address` is an instruction start (or the code's end when `end_ok`).
bool at_boundary(const Program& p, const std::vector<bool>& boundaries, uint32_t address, bool end_ok) {
  if (address < p.code_origin || address % 4) return false;
  const uint64_t index = (address - p.code_origin) / 4;
  if (index == boundaries.size()) return end_ok;
  return index < boundaries.size() && boundaries[index];
}

void load_blocks(In& in, Program& p, const std::vector<bool>& boundaries) {
  const uint32_t n = in.count("block count", 8);
  p.blocks.resize(n);
  for (uint32_t k = 0; k < n; ++k) {
    Block& b = p.blocks[k];
    const size_t at = in.pos;
    b.kernel = in.u32("block kernel");
    b.address = in.u32("block address");
    if (b.kernel < 1 || b.kernel > isa::kMaxKernel) in.fail(at, "block kernel " + std::to_string(b.kernel) + " is outside 1..15");
    if (k > 0 && b.kernel <= p.blocks[k - 1].kernel) in.fail(at, "block of kernel " + std::to_string(b.kernel) + " is repeated or out of order");
    if (!at_boundary(p, boundaries, b.address, false)) in.fail(at + 4, "block of kernel " + std::to_string(b.kernel) + " starts at " + hex(b.address) + ", which is not an instruction");
  }
}

void dump_symbols(Out& out, const Program& p) {
  out.u32(static_cast<uint32_t>(p.symbols.size()));
  for (const Symbol& s : p.symbols) {
    out.u32(static_cast<uint32_t>(s.kind));
    out.u32(s.value);
    out.text(s.name);
  }
}

void load_symbols(In& in, Program& p, const std::vector<bool>& boundaries) {
  const uint32_t n = in.count("symbol count", 12);
  p.symbols.resize(n);
  for (uint32_t k = 0; k < n; ++k) {
    Symbol& s = p.symbols[k];
    const size_t at = in.pos;
    const uint32_t kind = in.u32("symbol kind");
    s.value = in.u32("symbol value");
    s.name = in.text("symbol name");
    if (!is_identifier(s.name)) in.fail(at + 8, "symbol name is not an identifier of 1..255 characters");
    if (k > 0 && s.name <= p.symbols[k - 1].name) in.fail(at + 8, "symbol '" + s.name + "' is repeated or out of order (symbols are sorted by name)");
    if (kind > static_cast<uint32_t>(SymbolKind::def)) in.fail(at, "symbol '" + s.name + "' has unknown kind " + std::to_string(kind));
    s.kind = static_cast<SymbolKind>(kind);
    if (s.kind == SymbolKind::def && s.value >= isa::kRegisterCount) in.fail(at + 4, "symbol '" + s.name + "' names register " + std::to_string(s.value) + ", outside 0..1023");
    if (s.kind == SymbolKind::label && !at_boundary(p, boundaries, s.value, true)) in.fail(at + 4, "label '" + s.name + "' at " + hex(s.value) + " is not an instruction address");
  }
}

void dump_lines(Out& out, const Program& p) {
  out.u32(static_cast<uint32_t>(p.files.size()));
  for (const std::string& f : p.files) out.text(f);
  out.u32(static_cast<uint32_t>(p.lines.size()));
  for (const LineEntry& e : p.lines)
    for (uint32_t v : {e.address, e.file, e.line, e.column}) out.u32(v);
}

void load_lines(In& in, Program& p, const std::vector<bool>& boundaries) {
  const uint32_t files = in.count("file count", 4);
  p.files.resize(files);
  for (std::string& f : p.files) {
    const size_t at = in.pos;
    f = in.text("file name");
    if (f.empty()) in.fail(at, "empty file name");
  }
  const uint32_t n = in.count("line entry count", 16);
  p.lines.resize(n);
  for (uint32_t k = 0; k < n; ++k) {
    LineEntry& e = p.lines[k];
    const size_t at = in.pos;
    for (uint32_t* v : {&e.address, &e.file, &e.line, &e.column}) *v = in.u32("line entry");
    if (!at_boundary(p, boundaries, e.address, false)) in.fail(at, "line entry for " + hex(e.address) + ", which is not an instruction address");
    if (k > 0 && e.address <= p.lines[k - 1].address) in.fail(at, "line entry for " + hex(e.address) + " is repeated or out of order");
    if (e.file >= files) in.fail(at + 4, "line entry names file " + std::to_string(e.file) + " of " + std::to_string(files));
    if (e.line == 0 || e.column == 0) in.fail(at + 8, "line and column are 1-based");
  }
}

// Runs `body` for the k-th section: checks its tag and that it uses exactly its declared length.
template <class Body>
void load_section(In& in, size_t k, Body body) {
  const size_t at = in.pos;
  in.need(8, "section header");
  if (std::memcmp(in.bytes.data() + in.pos, kSections[k].data(), 4) != 0)
    in.fail(at, "section " + std::to_string(k + 1) + " should be " + std::string(kSections[k].data(), 4) + " (unknown or misplaced section)");
  in.pos += 4;
  const uint32_t length = in.u32("section length");
  if (length > in.end - in.pos) in.fail(at + 4, std::string(kSections[k].data(), 4) + " section length " + std::to_string(length) + " overruns the file");
  const size_t outer_end = in.end;
  in.end = in.pos + length;
  body();
  if (in.pos != in.end) in.fail(in.pos, std::string(kSections[k].data(), 4) + " section has " + std::to_string(in.end - in.pos) + " unused bytes");
  in.end = outer_end;
}

template <class Body>
void dump_section(Out& out, size_t k, Body body) {
  out.raw(kSections[k].data(), 4);
  const size_t length_at = out.bytes.size();
  out.u32(0);
  body();
  out.patch(length_at, static_cast<uint32_t>(out.bytes.size() - length_at - 4));
}

}  // namespace

uint32_t crc32(std::span<const std::byte> bytes) {
  // zlib's crc32 takes a uInt length: feed it in chunks so any span size is covered.
  uLong crc = ::crc32(0L, Z_NULL, 0);
  for (std::size_t at = 0; at < bytes.size();) {
    const auto n = static_cast<uInt>(std::min<std::size_t>(bytes.size() - at, 1u << 30));
    crc = ::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data() + at), n);
    at += n;
  }
  return static_cast<uint32_t>(crc);
}

std::vector<std::byte> write(const Program& p) {
  Out out;
  dump_header(out);
  dump_section(out, 0, [&] { dump_config(out, p); });
  dump_section(out, 1, [&] { dump_code(out, p); });
  dump_section(out, 2, [&] { dump_memory(out, p); });
  dump_section(out, 3, [&] { dump_blocks(out, p); });
  dump_section(out, 4, [&] { dump_symbols(out, p); });
  dump_section(out, 5, [&] { dump_lines(out, p); });
  out.u32(crc32(out.bytes));
  return std::move(out.bytes);
}

Expected<Program, LoadError> read(std::span<const std::byte> bytes) {
  In in{bytes, 0, bytes.size()};
  Program p;
  try {
    check_header(in);
    // The checksum comes first so that damage is reported as damage, not as whatever field it hit.
    if (bytes.size() < in.pos + 4) in.fail(bytes.size(), "truncated: no room for the CRC-32");
    In crc{bytes, bytes.size() - 4, bytes.size()};
    const uint32_t stored = crc.u32("CRC-32");
    if (uint32_t actual = crc32(bytes.first(bytes.size() - 4)); actual != stored)
      in.fail(bytes.size() - 4, "CRC-32 mismatch (stored " + hex(stored) + ", computed " + hex(actual) + "): the file is damaged or truncated");
    in.end = bytes.size() - 4;
    std::vector<bool> boundaries;
    load_section(in, 0, [&] { load_config(in, p); });
    load_section(in, 1, [&] { load_code(in, p, boundaries); });
    if (!at_boundary(p, boundaries, p.entry, false)) in.fail(kEntryOffset, "entry address " + hex(p.entry) + " is not an instruction");
    load_section(in, 2, [&] { load_memory(in, p); });
    load_section(in, 3, [&] { load_blocks(in, p, boundaries); });
    load_section(in, 4, [&] { load_symbols(in, p, boundaries); });
    load_section(in, 5, [&] { load_lines(in, p, boundaries); });
    if (in.pos != in.end) in.fail(in.pos, std::to_string(in.end - in.pos) + " bytes after the last section");
  } catch (LoadError& e) {
    return unexpected(std::move(e));
  }
  return p;
}

}  // namespace vepro::object
