// The .vbin object file: write a Program to bytes and read it back with every field checked (docs/reference/formats.md).
#pragma once

#include "object/program.h"
#include "isa/expected.h"

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace vepro::object {

inline constexpr uint32_t kFormatVersion = 4;  // 2: CONF gained SFZ; 3: SCZ SLK SRA; 4: SMT SHX

struct LoadError {
  size_t offset;  // byte offset in the file where the inconsistency was found
  std::string reason;
  std::string message() const { return "byte " + std::to_string(offset) + ": " + reason; }
};

std::vector<std::byte> write(const Program& program);
Expected<Program, LoadError> read(std::span<const std::byte> bytes);

// CRC-32 (IEEE 802.3) of the bytes, computed by zlib; the object format and the network frames use it.
uint32_t crc32(std::span<const std::byte> bytes);

}  // namespace vepro::object
