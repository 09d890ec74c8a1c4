// `vepro gcode`: a setpoint stream CSV as RS-274 (G-code) for LinuxCNC and other controllers: G0 rapid, G1 feed moves.
#pragma once

#include <istream>
#include <ostream>

namespace vepro::cases {

struct GcodeOptions {
  double counts_per_mm = 1000;    // encoder counts per millimetre (all thesis cases: 1000)
  double feed_mm_per_min = 1000;  // F of the G1 moves: the stream carries no time base
};

// Decimals that keep every count: k for counts_per_mm = 10^k (exact), else one more than its digits (within
// 0.05 count).
int gcode_decimals(double counts_per_mm);

// Reads the CSV `vepro run` writes (header t,x,y[,z],plc,rapid,event; columns by name, x y rapid required) row
// by row and writes millimetres: the first setpoint as G0 (where the stream starts), then one line per setpoint
// that moves, G0 when its rapid flag is set, else G1; unchanged coordinates are left out (modal); a change of
// the PLC word and every event become comments. Throws StreamCsvError (cases/stream_csv.h) naming the line for
// a malformed row, an axis column other than x y z, or an empty stream; std::invalid_argument for bad options.
void write_gcode(std::istream& stream_csv, std::ostream& out, const GcodeOptions& options);

}  // namespace vepro::cases
