// A job's memory budget (--max-memory): its stream estimated before any work, and a guard on the stream as it runs.
#pragma once

#include "job_files.h"

#include "peripherals/setpoint.h"

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace vepro::jobs {

// Memory a job takes per setpoint of its stream, every stage together (planned offsets, the stream, the check's
// and the plots' copies, G-code): 108 B measured on a pocket of 7.8 M setpoints, 131 B on a finish of 3.6 M.
inline constexpr double kJobBytesPerSetpoint = 160;

inline constexpr std::uint64_t kDefaultJobMemory = std::uint64_t{4} << 30;  // 4 GiB

// A job refused for its options, not for its input: a stream over the budget, or options that contradict the
// input (a stock top below the profile). The commands exit 2 with it.
struct JobOptionError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// The most setpoints `max_memory` bytes hold (0: no limit).
std::uint64_t setpoint_budget(std::uint64_t max_memory);

// Throws JobOptionError naming `what` (how the estimate came about) when `setpoints` do not fit `max_memory`.
void check_budget(double setpoints, std::uint64_t max_memory, const std::string& what);

// About how many setpoints a pocket of `sets` makes: every level sweeps each region's area at the stepover,
// one setpoint per SIL step (the generic program's 50 µm), plus the walls' points. An overestimate for islands.
double pocket_setpoints(const std::vector<BaseSet>& sets, const PocketOptions& options);

// About how many setpoints `passes` finishing passes over the tool-tip curve `base` make (counts).
double finish_setpoints(const std::vector<CountPoint>& base, double passes, double pass_spacing_counts);

// The guard behind the estimate: keeps the job's stream in memory, and past `max_setpoints` (0: any number)
// takes nothing more and faults the VM at the OUT that met it (over() then tells why).
class BudgetSink : public periph::SetpointSink {
 public:
  BudgetSink(int dim, std::uint64_t max_setpoints) : memory(dim), max_setpoints_(max_setpoints) {}
  void write(const periph::SetpointBlock& block) override;
  bool over() const { return over_; }
  periph::MemorySink memory;
  output::JobProgress* progress = nullptr;  // told the setpoints so far

 private:
  std::uint64_t max_setpoints_;
  bool over_ = false;
};

}  // namespace vepro::jobs
