// `vepro dy10 encode|decode|info`: CSV trajectories to ΔY10 images and containers, back, and their statistics.
#include "command.h"
#include "file_error.h"
#include "file_options.h"
#include "interrupt.h"
#include "number_option.h"
#include "output_file.h"
#include "dy10/container.h"
#include "dy10/dy10.h"
#include "dy10/stream.h"

#include <fmt/format.h>

#include <charconv>
#include <fstream>
#include <iostream>
#include <sstream>

namespace vepro::cli {
namespace {

namespace dy = vepro::dy10;

// A refusal of the user's input, already naming the file and the place in it.
struct InputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// SIGINT or SIGTERM stopped a long output after `rows` whole rows.
struct Interrupted {
  uint64_t rows;
  std::string output;
};

std::string trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string_view::npos) return {};
  return std::string(s.substr(first, s.find_last_not_of(" \t\r") - first + 1));
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    fields.push_back(trim(std::string_view(line).substr(start, comma - start)));
    if (comma == std::string::npos) return fields;
    start = comma + 1;
  }
}

// A CSV with a header row of names and one int64 per field; blank lines are skipped.
std::vector<dy::Axis> read_csv(const std::string& path) {
  std::string why = unreadable_reason(path);
  std::ifstream in;
  if (why.empty()) in.open(path);
  if (why.empty() && !in) why = errno_text();
  if (!why.empty()) throw InputError(fmt::format("{}: cannot open for reading: {}", path, why));
  std::vector<dy::Axis> columns;
  std::string line;
  for (uint64_t number = 1; std::getline(in, line); ++number) {
    if (trim(line).empty()) continue;
    const std::vector<std::string> fields = split(line);
    if (columns.empty()) {
      for (const std::string& name : fields) {
        if (name.empty()) throw InputError(fmt::format("{}:{}: the header row has an empty column name", path, number));
        columns.push_back({name, {}});
      }
      continue;
    }
    if (fields.size() != columns.size())
      throw InputError(fmt::format("{}:{}: {} fields, the header has {}", path, number, fields.size(), columns.size()));
    for (std::size_t c = 0; c < fields.size(); ++c) {
      int64_t value = 0;
      const std::string& f = fields[c];
      const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), value);
      if (ec != std::errc{} || end != f.data() + f.size() || f.empty())
        throw InputError(fmt::format("{}:{}: column {} ('{}'): '{}' is not a 64-bit integer", path, number, c + 1,
                                     columns[c].name, f));
      columns[c].samples.push_back(value);
    }
  }
  if (in.bad()) throw InputError(fmt::format("{}: read error", path));
  if (columns.empty()) throw InputError(fmt::format("{}: no header row", path));
  return columns;
}

// To the file, or to standard output for "-".
void write_text(const std::string& path, std::string_view text) {
  OutputFile out(path);
  if (!out.is_open()) throw InputError(fmt::format("{}: cannot open for writing: {}", path, out.why()));
  out.stream().write(text.data(), static_cast<std::streamsize>(text.size()));
  if (!out.finish()) throw InputError(fmt::format("{}: write error: {}", out.name(), errno_text()));
}

// Little-endian 32-bit words, as dy10::write_word_file writes them.
void write_words(const std::string& path, std::span<const uint32_t> words) {
  std::string bytes(words.size() * 4, '\0');
  for (std::size_t i = 0; i < words.size(); ++i)
    for (int b = 0; b < 4; ++b) bytes[4 * i + b] = static_cast<char>(words[i] >> (8 * b) & 0xFF);
  write_text(path, bytes);
}

struct EncodeOptions {
  std::string input, output, axis;
  std::optional<int> order;  // none: auto
};

void encode_file(const EncodeOptions& o) {
  const std::optional<int> order = o.order;
  std::vector<dy::Axis> columns = read_csv(o.input);
  if (!o.axis.empty()) {
    const auto it = std::find_if(columns.begin(), columns.end(), [&](const dy::Axis& a) { return a.name == o.axis; });
    if (it == columns.end()) throw InputError(fmt::format("{}: no column named '{}'", o.input, o.axis));
    columns = {std::move(*it)};
  }
  std::vector<uint32_t> words;
  try {
    // One column that fits is one bare image as in the contract; more columns, or a longer one, need the
    // container.
    if (columns.size() == 1 && columns[0].samples.size() <= dy::kMaxSamples)
      words = order ? dy::encode(columns[0].samples, *order) : dy::encode_auto(columns[0].samples);
    else
      words = dy::write_container(columns, order);
  } catch (const dy::Error& e) {
    throw InputError(fmt::format("{}: {}", o.input, e.what()));
  }
  write_words(o.output, words);
}

// The axes of a bare image (named "y") or of a container.
std::vector<dy::ContainerAxis> read_axes(const std::string& path, const std::vector<uint32_t>& words) {
  try {
    if (dy::is_container(words)) return dy::read_container(words);
    dy::Decoded decoded = dy::decode(words);
    if (decoded.words_used != words.size())
      throw dy::Error(fmt::format("word {}: {} words of trailing garbage after the image", decoded.words_used,
                                  words.size() - decoded.words_used));
    return {{"y", std::move(decoded.samples), {std::span<const uint32_t>(words)}}};
  } catch (const dy::Error& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
}

std::vector<int64_t> read_feed_profile(const std::string& path) {
  std::vector<dy::Axis> columns = read_csv(path);
  if (columns.size() != 1)
    throw InputError(fmt::format("{}: a feed profile has one column, this one has {}", path, columns.size()));
  return std::move(columns[0].samples);
}

struct DecodeOptions {
  std::string input, output, feed_profile;
  std::optional<int64_t> feed_const;
  int64_t f_max = 100;
};

void decode_file(const DecodeOptions& o) {
  const std::vector<uint32_t> words = dy::read_word_file(o.input);
  const std::vector<dy::ContainerAxis> axes = read_axes(o.input, words);
  for (const auto& a : axes)
    if (a.samples.size() != axes[0].samples.size())
      throw InputError(fmt::format("{}: axis '{}' has {} samples, '{}' has {}: CSV rows need equal lengths", o.input,
                                   a.name, a.samples.size(), axes[0].name, axes[0].samples.size()));
  const bool interpolated = o.feed_const || !o.feed_profile.empty();
  if (interpolated && axes[0].samples.empty()) throw InputError(fmt::format("{}: there are no samples to feed along", o.input));
  std::vector<int64_t> feeds;
  if (!o.feed_const && !o.feed_profile.empty()) {  // --feed-const is checked against --f-max while parsing
    feeds = read_feed_profile(o.feed_profile);
    for (std::size_t i = 0; i < feeds.size(); ++i)
      if (feeds[i] < -o.f_max || feeds[i] > o.f_max)
        throw InputError(fmt::format("{}:{}: feedrate {} is outside [-{}, {}]", o.feed_profile, i + 2, feeds[i],
                                     o.f_max, o.f_max));
  }

  // The rows go out in chunks as they are made: a slow feed makes a stream far longer than the image, and its
  // memory must not grow with it. A signal ends the output after the last whole chunk.
  OutputFile out(o.output);
  if (!out.is_open()) throw InputError(fmt::format("{}: cannot open for writing: {}", o.output, out.why()));
  catch_interrupts();
  std::string csv;
  uint64_t rows = 0;
  auto put_chunk = [&] {
    out.stream().write(csv.data(), static_cast<std::streamsize>(csv.size()));
    if (!out.stream()) throw InputError(fmt::format("{}: write error: {}", out.name(), errno_text()));
    csv.clear();
  };
  for (std::size_t a = 0; a < axes.size(); ++a) csv += (a ? "," : "") + axes[a].name;
  csv += '\n';
  auto row = [&](auto&& value_of) {
    for (std::size_t a = 0; a < axes.size(); ++a) fmt::format_to(std::back_inserter(csv), "{}{}", a ? "," : "", value_of(axes[a]));
    csv += '\n';
    ++rows;
    if (csv.size() < (std::size_t{1} << 16)) return;
    put_chunk();
    if (!interrupted()) return;
    if (!out.finish()) throw InputError(fmt::format("{}: write error: {}", out.name(), errno_text()));
    throw Interrupted{rows, out.name()};
  };
  auto finish = [&] {
    put_chunk();
    if (!out.finish()) throw InputError(fmt::format("{}: write error: {}", out.name(), errno_text()));
  };

  if (!interpolated) {
    for (std::size_t k = 0; k < axes[0].samples.size(); ++k) row([k](const dy::ContainerAxis& a) { return a.samples[k]; });
    return finish();
  }
  dy::Interpolator phase(axes[0].samples.size(), o.f_max);
  if (o.feed_const && *o.feed_const < 0) phase.seek(axes[0].samples.size() - 1);
  auto setpoints = [&] {
    row([&](const dy::ContainerAxis& a) {
      const uint64_t i = phase.index();
      return phase.interpolate(a.samples[i], i + 1 < a.samples.size() ? a.samples[i + 1] : a.samples[i]);
    });
  };
  setpoints();
  if (o.feed_const) {
    while (*o.feed_const > 0 ? !phase.at_end() : !phase.at_start()) {
      phase.tick(*o.feed_const);
      setpoints();
    }
  } else {
    for (int64_t f : feeds) {
      phase.tick(f);
      setpoints();
    }
  }
  finish();
}

std::string percent(double part, double whole) { return whole == 0 ? "-" : fmt::format("{:.2f}%", 100 * part / whole); }

void print_image_info(std::string& out, std::span<const uint32_t> image) {
  const dy::ImageInfo i = dy::image_info(image);
  const double bytes = 4.0 * static_cast<double>(i.total_words);
  fmt::format_to(std::back_inserter(out), "  header: order n = {}, samples L = {}, LF words w1 = {}, ZF index w2 = {}\n",
                 i.order, i.samples, i.lf_words, i.zf_index);
  std::string ics;
  for (int32_t v : i.ic) ics += fmt::format(" {}", v);
  fmt::format_to(std::back_inserter(out), "  IC:{}\n", ics.empty() ? " (none)" : ics);
  fmt::format_to(std::back_inserter(out),
                 "  fields: LF {} bits, AF {} bits ({} words each), SF {} bits ({} words), ZF {} bits ({} words)\n",
                 i.lf_bits, i.lf_bits, i.lf_words, i.sf_bits, i.sf_words, i.zf_bits, i.zf_words);
  fmt::format_to(std::back_inserter(out), "  items: {} for {} differences ({} non-zero, {} zero runs)\n", i.items,
                 i.differences, i.sf_bits, i.zero_runs);
  fmt::format_to(std::back_inserter(out), "  size: {} words = {} bytes, {} bits/sample\n", i.total_words, bytes,
                 i.samples ? fmt::format("{:.3f}", bytes * 8 / i.samples) : "-");
  fmt::format_to(std::back_inserter(out), "  ratio: {} of raw int32, {} of raw {}-byte samples (minimal width)\n",
                 percent(bytes, 4.0 * i.samples), percent(bytes, static_cast<double>(i.min_sample_bytes) * i.samples),
                 i.min_sample_bytes);
  const double bound_bytes = i.entropy_bits * static_cast<double>(i.differences) / 8;
  fmt::format_to(std::back_inserter(out),
                 "  order-0 entropy of D: {:.4f} bits/difference, bound {:.0f} bytes for D (ΔY10 fields: {} bytes)\n",
                 i.entropy_bits, bound_bytes, 4 * (i.total_words - dy::kHeaderWords - i.order));
}

void info_file(const std::string& path) {
  const std::vector<uint32_t> words = dy::read_word_file(path);
  const std::vector<dy::ContainerAxis> axes = read_axes(path, words);
  std::string out;
  if (dy::is_container(words))
    fmt::format_to(std::back_inserter(out), "{}: ΔY10 container, {} words, {} axes\n", path, words.size(), axes.size());
  else
    fmt::format_to(std::back_inserter(out), "{}: ΔY10 image, {} words\n", path, words.size());
  for (const auto& axis : axes)
    for (std::size_t i = 0; i < axis.images.size(); ++i) {
      fmt::format_to(std::back_inserter(out), "axis {} image {}:\n", axis.name, i);
      print_image_info(out, axis.images[i]);
    }
  std::cout << out;
}

// Runs one subcommand, turning every refusal into the documented message and exit code.
template <class Body>
int guarded(const char* command, const std::string& file, Body body) {
  try {
    body();
    return kExitOk;
  } catch (const UsageError& e) {
    std::cerr << "vepro dy10 " << command << ": error: " << e.what() << '\n';
    return kExitUsage;
  } catch (const Interrupted& e) {
    std::cerr << "vepro dy10 " << command << ": interrupted by " << interrupt_name() << " after " << e.rows << " rows; "
              << e.output << " holds them whole\n";
    return interrupt_exit_code();
  } catch (const InputError& e) {
    std::cerr << "vepro dy10 " << command << ": error: " << e.what() << '\n';
    return kExitInputError;
  } catch (const dy::Error& e) {
    // Word-file I/O and the codec name the file themselves only for I/O; add it for the rest.
    const std::string what = e.what();
    std::cerr << "vepro dy10 " << command << ": error: " << (what.starts_with(file) ? what : file + ": " + what)
              << '\n';
    return kExitInputError;
  } catch (const std::exception& e) {
    std::cerr << "vepro dy10 " << command << ": internal error: " << file << ": " << e.what() << '\n';
    return kExitInternal;
  }
}

RegisterCommand reg{40, [](CLI::App& app, int& rc) {
  auto* dy10 = app.add_subcommand("dy10", "ΔY10 trajectory codec: encode CSV, decode (optionally at a feedrate), info");
  dy10->require_subcommand(1);

  static EncodeOptions enc;
  auto* e = dy10->add_subcommand("encode", "CSV (header row, one column per axis) to a ΔY10 image or container");
  add_input(*e, "input", enc.input, "CSV file")->required();
  add_output(*e, "-o,--output", enc.output, "output .dy10 file (- for standard output)")->required();
  NumberRange order = whole(0, dy::kMaxOrder);
  order.word = "auto";
  add_number(*e, "--order", enc.order, "difference order, or auto: the smallest image per axis (default auto)", order);
  e->add_option("--axis", enc.axis, "encode only this column, as one bare image");
  e->callback([&rc] { rc = guarded("encode", enc.input, [] { encode_file(enc); }); });

  static DecodeOptions dec;
  auto* d = dy10->add_subcommand("decode", "ΔY10 image or container to CSV, optionally interpolated at a feedrate");
  add_input(*d, "input", dec.input, "ΔY10 file")->required();
  add_output(*d, "-o,--output", dec.output, "output CSV file (- for standard output)")->required();
  auto* fc = add_number(*d, "--feed-const", dec.feed_const, "constant feedrate F, within --f-max either way, not 0",
                        whole(-int64_t{INT32_MAX}, INT32_MAX));
  auto* fp = add_input(*d, "--feed", dec.feed_profile, "CSV with one column: the feedrate of each tick");
  fc->excludes(fp);
  add_number(*d, "--f-max", dec.f_max, "the feedrate that reproduces the samples", whole(1, INT32_MAX));
  after_parse(*d, [] {
    if (!dec.feed_const) return;
    const std::string value = std::to_string(*dec.feed_const);
    if (*dec.feed_const == 0) refuse("dy10 decode", "--feed-const", value, "never reaches the end (must not be 0)");
    if (*dec.feed_const < -dec.f_max || *dec.feed_const > dec.f_max)
      refuse("dy10 decode", "--feed-const", value, fmt::format("must be in -{0}..{0}, the --f-max", dec.f_max));
  });
  d->callback([&rc] { rc = guarded("decode", dec.input, [] { decode_file(dec); }); });

  static std::string info_input;
  auto* i = dy10->add_subcommand("info", "header, field sizes, bits/sample, ratios and the entropy bound");
  i->add_option("input", info_input, "ΔY10 file")->required();
  i->callback([&rc] { rc = guarded("info", info_input, [] { info_file(info_input); }); });
}};

}  // namespace
}  // namespace vepro::cli
