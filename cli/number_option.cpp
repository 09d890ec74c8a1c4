// Strict parsing and range checks of numeric options, their registry and its listing (number_option.h).
#include "number_option.h"

#include <charconv>
#include <cmath>
#include <memory>
#include <set>
#include <utility>

namespace vepro::cli {

NumberRange real(double min, double max, std::string unit) {
  NumberRange r;
  r.min = min, r.max = max, r.unit = std::move(unit);
  return r;
}

NumberRange whole(std::int64_t min, std::uint64_t max, std::string unit) {
  NumberRange r;
  r.whole = true, r.whole_min = min, r.whole_max = max, r.unit = std::move(unit);
  r.min = static_cast<double>(min), r.max = static_cast<double>(max);
  return r;
}

std::vector<NumberOptionInfo>& number_option_registry() {
  static std::vector<NumberOptionInfo> registry;
  return registry;
}

std::string default_text_of(double value) {
  if (value == std::trunc(value) && std::fabs(value) < 1e15) return std::to_string(static_cast<long long>(value));  // 100000, not 1e+05
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, value).ptr;  // shortest form that reads back exactly
  return std::string(buf, end);
}

namespace {

std::string with_unit(std::string range, const std::string& unit) {
  if (unit.empty()) return range;
  return range + (unit == "%" || unit == "\u2030" || unit == "\u00b0" ? "" : " ") + unit;
}

std::string bounds(const NumberRange& r) {
  if (r.whole) return std::to_string(r.whole_min) + ".." + std::to_string(r.whole_max);
  return default_text_of(r.min) + ".." + default_text_of(r.max);
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// [+-]digits[.digits][e[+-]digits] (or .digits): what every numeric option accepts; no nan, inf, hex or spaces.
bool decimal_syntax(const std::string& s, bool whole) {
  std::size_t i = 0, digits = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  if (whole) return digits > 0 && i == s.size();
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exponent = 0;
    while (i < s.size() && is_digit(s[i])) ++i, ++exponent;
    if (exponent == 0) return false;
  }
  return i == s.size();
}

std::string shown(const std::string& text) { return text.empty() ? "''" : text; }

}  // namespace

std::string describe(const NumberRange& r) {
  std::string text = with_unit(bounds(r), r.unit);
  if (!r.suffix.empty())
    text += ", or " + with_unit(default_text_of(r.suffix_min) + ".." + default_text_of(r.suffix_max), r.suffix_unit) +
            " written with " + r.suffix;
  if (!r.word.empty()) text += ", or " + r.word;
  return text;
}

void refuse(const std::string& command, const std::string& option, const std::string& text, const std::string& why) {
  throw OptionValueError("vepro " + command + ": error: " + option + ' ' + shown(text) + ": " + why);
}

Quantity parse_number(const std::string& command, const std::string& option, const std::string& text, const NumberRange& r) {
  Quantity q;
  if (!r.word.empty() && text == r.word) {
    q.word = true;
    return q;
  }
  std::string number = text;
  if (!r.suffix.empty() && number.size() > r.suffix.size() && number.ends_with(r.suffix)) {
    number.resize(number.size() - r.suffix.size());
    q.suffixed = true;
  }
  const std::string must = "must be in " + describe(r);
  if (!decimal_syntax(number, r.whole)) refuse(command, option, text, (r.whole ? "not a whole number; " : "not a number; ") + must);
  const char* begin = number.data() + (number[0] == '+');  // from_chars takes no '+'
  const char* end = number.data() + number.size();
  if (r.whole) {
    // Through 64 bits: a value beyond them is out of range, never wrapped.
    bool in = false;
    if (number[0] == '-') {
      std::int64_t v = 0;
      const auto [ptr, ec] = std::from_chars(begin, end, v);
      in = ec == std::errc{} && ptr == end && v >= r.whole_min;
      q.value = static_cast<double>(v);
      q.negative = v < 0, q.magnitude = std::uint64_t{0} - static_cast<std::uint64_t>(v);
    } else {
      std::uint64_t v = 0;
      const auto [ptr, ec] = std::from_chars(begin, end, v);
      in = ec == std::errc{} && ptr == end && v <= r.whole_max &&
           (r.whole_min <= 0 || v >= static_cast<std::uint64_t>(r.whole_min));
      q.value = static_cast<double>(v);
      q.magnitude = v;
    }
    if (!in) refuse(command, option, text, must);
    return q;
  }
  double v = 0;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  const double lo = q.suffixed ? r.suffix_min : r.min, hi = q.suffixed ? r.suffix_max : r.max;
  // A value beyond double's range (1e400) is out of range; one below its smallest (1e-400) reads as 0.
  if (ec == std::errc::result_out_of_range) v = std::fabs(std::strtod(number.c_str(), nullptr)) < 1 ? 0.0 : HUGE_VAL;
  else if (ec != std::errc{} || ptr != end) refuse(command, option, text, "not a number; " + must);
  if (!(v >= lo && v <= hi)) refuse(command, option, text, must);
  q.value = v == 0 ? 0.0 : v;  // -0 is 0
  return q;
}

std::string command_path(const CLI::App& sub) {
  std::string path = sub.get_name();
  for (const CLI::App* p = sub.get_parent(); p && p->get_parent(); p = p->get_parent()) path = p->get_name() + ' ' + path;
  return path;
}

namespace {

std::string help_with_range(const std::string& help, const NumberRange& range) { return help + " [" + describe(range) + "]"; }

void enter(const CLI::App& sub, const CLI::Option* opt, const NumberRange& range, bool list) {
  number_option_registry().push_back({command_path(sub), opt->get_name(), range, list});
}

}  // namespace

CLI::Option* add_number_text(CLI::App& sub, const std::string& names, std::function<void(const Quantity&)> store,
                             const std::string& help, const NumberRange& range, const std::string& default_text) {
  auto name = std::make_shared<std::string>();  // the option's name as CLI11 shows it, known once it is added
  auto* opt = sub.add_option_function<std::string>(
      names, [command = command_path(sub), name, range, store = std::move(store)](const std::string& text) {
        store(parse_number(command, *name, text, range));
      },
      help_with_range(help, range));
  *name = opt->get_name();
  opt->type_name(range.whole ? "INTEGER" : "NUMBER");
  if (!default_text.empty()) opt->default_str(default_text);
  enter(sub, opt, range, false);
  return opt;
}

CLI::Option* add_number_list_text(CLI::App& sub, const std::string& names, std::function<void(const std::vector<double>&)> store,
                                  const std::string& help, const NumberRange& range, std::size_t count) {
  auto name = std::make_shared<std::string>();
  auto* opt = sub.add_option_function<std::vector<std::string>>(
      names, [command = command_path(sub), name, range, count, store = std::move(store)](const std::vector<std::string>& texts) {
        const std::string& option = *name;
        std::vector<double> values;
        for (const std::string& text : texts) {
          // Each occurrence is a comma-separated list; an empty item (1,,2 or '') is a typing error, not a 0.
          std::size_t start = 0;
          for (;;) {
            const std::size_t comma = text.find(',', start);
            const std::string item = text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
            if (item.empty()) refuse(command, option, text, "an empty item; expected numbers separated by commas, each in " + describe(range));
            values.push_back(parse_number(command, option, item, range).value);
            if (comma == std::string::npos) break;
            start = comma + 1;
          }
        }
        if (count && values.size() != count)
          refuse(command, option, texts.empty() ? std::string() : texts.back(),
                 "expected " + std::to_string(count) + " numbers separated by commas, got " + std::to_string(values.size()));
        store(values);
      },
      help_with_range(help, range) + (count ? "" : ", comma-separated"));
  *name = opt->get_name();
  opt->type_name("LIST")->allow_extra_args(false);
  enter(sub, opt, range, true);
  return opt;
}

CLI::Option* add_choice(CLI::App& sub, const std::string& names, std::string& value, const std::string& help,
                        const std::vector<std::string>& choices) {
  std::string listed, bar;
  for (const std::string& c : choices) {
    listed += (listed.empty() ? "" : ", ") + c;
    bar += (bar.empty() ? "" : "|") + c;
  }
  auto name = std::make_shared<std::string>();
  auto* opt = sub.add_option_function<std::string>(
      names, [command = command_path(sub), name, choices, listed, &value](const std::string& text) {
        for (const std::string& c : choices)
          if (c == text) {
            value = text;
            return;
          }
        refuse(command, *name, text, "must be one of " + listed);
      },
      help);
  *name = opt->get_name();
  opt->type_name(bar);
  if (!value.empty()) opt->default_str(value);
  return opt;
}

void list_numeric_options(const CLI::App& app, std::ostream& out) {
  std::set<std::pair<std::string, std::string>> registered;
  for (const NumberOptionInfo& n : number_option_registry()) {
    registered.insert({n.command, n.option});
    const std::string lo = n.range.whole ? std::to_string(n.range.whole_min) : default_text_of(n.range.min);
    const std::string hi = n.range.whole ? std::to_string(n.range.whole_max) : default_text_of(n.range.max);
    out << "number\t" << n.command << '\t' << n.option << '\t' << lo << '\t' << hi << '\t' << (n.range.whole ? "whole" : "real")
        << '\t' << (n.list ? "list" : "one") << '\t' << n.range.unit << '\n';
  }
  // Options CLI11 converts to numbers itself would take nan, 1e308 and wrap-arounds past this file's checks.
  static const std::set<std::string> kCli11Numbers{"FLOAT", "INT", "UINT", "NUMBER", "INTEGER"};
  std::function<void(const CLI::App&)> walk = [&](const CLI::App& sub) {
    const auto subs = sub.get_subcommands([](const CLI::App*) { return true; });
    if (subs.empty() && sub.get_parent()) out << "command\t" << command_path(sub) << '\n';
    for (const CLI::Option* opt : sub.get_options())
      if (kCli11Numbers.count(opt->get_type_name()) && !registered.count({command_path(sub), opt->get_name()}))
        out << "unvalidated\t" << command_path(sub) << '\t' << opt->get_name() << '\t' << opt->get_type_name() << '\n';
    for (const CLI::App* s : subs) walk(*s);
  };
  walk(app);
}

}  // namespace vepro::cli
