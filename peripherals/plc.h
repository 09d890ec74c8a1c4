// The PLC register P of §5.4.1: spindle speed, rotation, coolant and tool packed into one 32-bit word.
#pragma once

#include <cstdint>
#include <string>

namespace vepro::periph {

struct PlcState {
  uint32_t spindle_rpm = 0;  // bits 0-23; 0 stops the spindle
  bool clockwise = false;    // bit 24
  bool coolant = false;      // bit 25
  uint32_t tool = 0;         // bits 26-31
};

inline constexpr uint32_t kPlcMaxRpm = (1u << 24) - 1;
inline constexpr uint32_t kPlcMaxTool = 63;

PlcState decode_plc(uint32_t word);
// Throws std::invalid_argument when the speed or the tool does not fit its field.
uint32_t encode_plc(const PlcState& state);
// "20000 rpm CW coolant on tool 5"
std::string describe_plc(const PlcState& state);

// The register itself: what the last PLC command loaded; the DCU stamps it on every setpoint.
class Plc {
 public:
  void load(uint32_t word) { word_ = word; }
  uint32_t word() const { return word_; }
  PlcState state() const { return decode_plc(word_); }

 private:
  uint32_t word_ = 0;
};

}  // namespace vepro::periph
