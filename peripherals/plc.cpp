// Packing and unpacking of the PLC word (SPEC-NOTES "PLC register").
#include "plc.h"

#include <stdexcept>

namespace vepro::periph {

PlcState decode_plc(uint32_t word) {
  return {word & kPlcMaxRpm, ((word >> 24) & 1u) != 0, ((word >> 25) & 1u) != 0, word >> 26};
}

uint32_t encode_plc(const PlcState& state) {
  if (state.spindle_rpm > kPlcMaxRpm)
    throw std::invalid_argument("PLC spindle speed " + std::to_string(state.spindle_rpm) + " rpm exceeds the 24-bit field");
  if (state.tool > kPlcMaxTool)
    throw std::invalid_argument("PLC tool " + std::to_string(state.tool) + " exceeds the 6-bit field (0..63)");
  return state.spindle_rpm | (uint32_t{state.clockwise} << 24) | (uint32_t{state.coolant} << 25) | (state.tool << 26);
}

std::string describe_plc(const PlcState& state) {
  return std::to_string(state.spindle_rpm) + " rpm " + (state.clockwise ? "CW" : "CCW") + " coolant " +
         (state.coolant ? "on" : "off") + " tool " + std::to_string(state.tool);
}

}  // namespace vepro::periph
