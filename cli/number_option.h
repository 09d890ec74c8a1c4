// Numeric command-line options: declared with a documented range and unit, parsed strictly, checked at parse time.
#pragma once

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace vepro::cli {

// A bad option value, found while the command line is parsed: main prints what() as it is and exits kExitUsage.
// A CLI::ParseError so that it leaves CLI11's parse like CLI11's own errors, before any subcommand runs.
class OptionValueError : public CLI::ParseError {
 public:
  explicit OptionValueError(const std::string& message) : CLI::ParseError("OptionValueError", message, 2) {}
};

// What an option accepts. Reals are decimals with an optional sign and exponent; whole numbers are decimal digits
// with an optional sign. '', nan, inf, hex and trailing characters are refused by both.
struct NumberRange {
  double min = 0, max = 0;  // for whole numbers the bounds below are used instead
  std::string unit;         // shown after the range: "mm", "mm/min", "counts", "" for a plain number
  bool whole = false;
  std::int64_t whole_min = 0;
  std::uint64_t whole_max = 0;
  // A value written with this suffix ("2.5mm", "500‰") is read in the suffix's own range, and reported as such.
  std::string suffix;
  double suffix_min = 0, suffix_max = 0;
  std::string suffix_unit;
  // A word accepted instead of a number ("auto"): the option's std::optional target is left empty.
  std::string word;
};

NumberRange real(double min, double max, std::string unit);
NumberRange whole(std::int64_t min, std::uint64_t max, std::string unit = "");

// A parsed value: `suffixed` when it was written with the range's suffix (then in the suffix's range).
struct Quantity {
  double value = 0;
  bool suffixed = false;
  bool word = false;  // the range's word was given instead of a number
  // A whole number exactly (a double holds only 53 bits): its magnitude and sign.
  std::uint64_t magnitude = 0;
  bool negative = false;
  template <class T>
  T whole_as() const {  // in C++20 the conversion of the wrapped difference is the two's complement value
    return negative ? static_cast<T>(static_cast<std::int64_t>(std::uint64_t{0} - magnitude)) : static_cast<T>(magnitude);
  }
};

// One option of the registry `vepro --list-numeric-options` prints (the CLI property test reads it).
struct NumberOptionInfo {
  std::string command;  // "pocket", "dy10 decode"
  std::string option;   // its longest name: "--depth", or the positional's name
  NumberRange range;
  bool list = false;
};
std::vector<NumberOptionInfo>& number_option_registry();

// "0.001..1000 mm" (whole numbers as written, reals in their shortest exact form).
std::string describe(const NumberRange& range);

// The value of `text` for `option` of `command`; throws OptionValueError naming both and the range.
Quantity parse_number(const std::string& command, const std::string& option, const std::string& text, const NumberRange& range);

// `vepro <command>: error: <option> <text>: <why>` as an OptionValueError (for checks across options after parsing).
[[noreturn]] void refuse(const std::string& command, const std::string& option, const std::string& text, const std::string& why);

// The subcommand's path for messages: "pocket", "dy10 decode".
std::string command_path(const CLI::App& sub);

// Declare the option (its help followed by the range; `default_text`, when not empty, shown as the default) and
// enter it in the registry; `store` receives each parsed value.
CLI::Option* add_number_text(CLI::App& sub, const std::string& names, std::function<void(const Quantity&)> store,
                             const std::string& help, const NumberRange& range, const std::string& default_text);
CLI::Option* add_number_list_text(CLI::App& sub, const std::string& names, std::function<void(const std::vector<double>&)> store,
                                  const std::string& help, const NumberRange& range, std::size_t count);

// A default as the help shows it: 1000, 0.5, 1e-06.
std::string default_text_of(double value);

// A numeric option into `value` (arithmetic, or std::optional of it: unset until given, or by the range's word).
template <class T>
CLI::Option* add_number(CLI::App& sub, const std::string& names, T& value, const std::string& help, const NumberRange& range) {
  if constexpr (std::is_arithmetic_v<T>) {
    if (std::is_integral_v<T> && !range.whole) throw std::logic_error(names + ": an integer option needs a whole-number range");
    // A default outside the range (NaN, or 0 for "not given") means something the help says in words.
    const auto shown = static_cast<double>(value);
    const bool meaningful = shown >= range.min && shown <= range.max;
    return add_number_text(
        sub, names,
        [&value](const Quantity& q) {
          if constexpr (std::is_integral_v<T>) value = q.whole_as<T>();
          else value = static_cast<T>(q.value);
        },
        help, range, meaningful ? default_text_of(shown) : std::string());
  } else {
    using V = typename T::value_type;
    if (std::is_integral_v<V> && !range.whole) throw std::logic_error(names + ": an integer option needs a whole-number range");
    return add_number_text(
        sub, names,
        [&value, word = !range.word.empty()](const Quantity& q) {
          if (word && q.word) value.reset();
          else if constexpr (std::is_integral_v<V>) value = q.whole_as<V>();
          else value = static_cast<V>(q.value);
        },
        help, range, value ? default_text_of(static_cast<double>(*value)) : std::string());
  }
}

// A number whose suffix matters (`--stepover 0.5` or `2.5mm`): stored as a Quantity.
inline CLI::Option* add_quantity(CLI::App& sub, const std::string& names, Quantity& value, const std::string& help,
                                 const NumberRange& range, const std::string& default_text) {
  return add_number_text(sub, names, [&value](const Quantity& q) { value = q; }, help, range, default_text);
}

// A comma-separated list of numbers (`-r 1,2`, also given as `-r 1 -r 2`); no item may be empty. `count`: exactly
// that many items when not 0.
template <class T>
CLI::Option* add_number_list(CLI::App& sub, const std::string& names, std::vector<T>& values, const std::string& help,
                             const NumberRange& range, std::size_t count = 0) {
  return add_number_list_text(
      sub, names, [&values](const std::vector<double>& v) { values.assign(v.begin(), v.end()); }, help, range, count);
}

// A choice among words, listed plainly in the help and in the error.
CLI::Option* add_choice(CLI::App& sub, const std::string& names, std::string& value, const std::string& help,
                        const std::vector<std::string>& choices);

// Prints the registry (lines `number`), every leaf subcommand (`command`) and every option CLI11 reads as a number
// without this file's helpers (`unvalidated`), for the CLI property test.
void list_numeric_options(const CLI::App& app, std::ostream& out);

}  // namespace vepro::cli

namespace vepro::cli::ranges {

// Ranges several commands share (docs/reference/cli.md lists every option's). Lengths stay within ±2000 mm and counts per mm
// within 100,000, so every coordinate they make is at most 2e8 counts, well inside 32 bits.
inline NumberRange z_mm() { return real(-1000, 1000, "mm"); }          // a Z on the part: the stock top
inline NumberRange height_mm() { return real(-1000, 2000, "mm"); }     // an absolute Z above it: safe and clearance planes
inline NumberRange clearance_mm() { return real(0.01, 1000, "mm"); }   // a height above the stock top
inline NumberRange tool_diameter_mm() { return real(0.01, 100, "mm"); }
inline NumberRange feed_mm_per_min() { return real(1, 100000, "mm/min"); }
inline NumberRange gcode_tolerance_mm() { return real(0, 1, "mm"); }  // 0: one G1 per setpoint
inline NumberRange counts_per_mm() { return real(1, 100000, "counts/mm"); }
inline NumberRange max_steps() { return whole(0, INT64_MAX); }   // instructions per kernel; 0: no limit
inline NumberRange step_um() { return real(1, 10000, "um"); }         // sampling step along a drawing, at 1000 counts/mm

}  // namespace vepro::cli::ranges
