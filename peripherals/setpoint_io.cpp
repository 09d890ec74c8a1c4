// Text and binary writers of the setpoint stream; every number is written in full, nothing is rounded.
#include "setpoint_io.h"

#include <charconv>
#include <stdexcept>
#include <string>

#include "curve.h"

namespace vepro::periph {

namespace {
void put_u32(std::ostream& out, uint32_t v) {
  char b[4] = {char(v & 0xFF), char(v >> 8 & 0xFF), char(v >> 16 & 0xFF), char(v >> 24 & 0xFF)};
  out.write(b, 4);
}
void put_u64(std::ostream& out, uint64_t v) {
  put_u32(out, static_cast<uint32_t>(v));
  put_u32(out, static_cast<uint32_t>(v >> 32));
}
template <class Int>
void append_number(std::string& text, Int v) {
  char digits[24];
  const auto end = std::to_chars(digits, digits + sizeof digits, v).ptr;
  text.append(digits, end);
}
}  // namespace

StreamFormat parse_stream_format(const std::string& name) {
  if (name == "csv") return StreamFormat::kCsv;
  if (name == "hal") return StreamFormat::kHal;
  if (name == "bin") return StreamFormat::kBin;
  throw std::invalid_argument("unknown format '" + name + "' (csv, hal or bin)");
}

std::string hal_config(int dim) { return std::string(static_cast<size_t>(dim), 'f') + "ubs"; }

StreamWriter::StreamWriter(std::ostream& out, StreamFormat format, int dim) : out_(out), format_(format), dim_(dim) {
  switch (format_) {
    case StreamFormat::kCsv:
      out_ << 't';
      for (int a = 1; a <= dim_; ++a) out_ << ',' << axis_name(a);
      out_ << ",plc,rapid,event\n";
      break;
    case StreamFormat::kHal: break;  // halstreamer reads bare sample lines
    case StreamFormat::kBin:
      out_.write(kBinMagic, 4);
      put_u32(out_, kBinVersion);
      put_u32(out_, static_cast<uint32_t>(dim_));
      count_at_ = out_.tellp();
      put_u64(out_, 0);
      break;
  }
}

void StreamWriter::write(const SetpointBlock& block) {
  // Text rows are formatted with to_chars into one buffer per block: a stream of a million rows spent most of
  // its time in the temporaries of string concatenation.
  std::string text;
  if (format_ != StreamFormat::kBin) text.reserve(block.size() * (8 + 12 * static_cast<size_t>(dim_)));
  for (size_t i = 0; i < block.size(); ++i, ++rows_) {
    auto row = block.row(i);
    bool event = block.flags[i] & kEvent;
    switch (format_) {
      case StreamFormat::kCsv:
        append_number(text, rows_);
        for (int32_t v : row) text += ',', append_number(text, v);
        text += ',', append_number(text, block.plc[i]);
        text += block.rapid(i) ? ",1," : ",0,";
        if (event) append_number(text, block.event[i]);
        text += '\n';
        break;
      case StreamFormat::kHal:
        for (int32_t v : row) append_number(text, v), text += ' ';
        append_number(text, block.plc[i]);
        text += block.rapid(i) ? " 1 " : " 0 ";
        append_number(text, event ? block.event[i] : 0);
        text += '\n';
        break;
      case StreamFormat::kBin:
        for (int32_t v : row) put_u32(out_, static_cast<uint32_t>(v));
        put_u32(out_, block.plc[i]);
        put_u32(out_, static_cast<uint32_t>(block.event[i]));
        out_.put(static_cast<char>(block.flags[i]));
        break;
    }
  }
  out_.write(text.data(), static_cast<std::streamsize>(text.size()));
}

void StreamWriter::finish() {
  if (format_ == StreamFormat::kBin) {
    std::streampos end = out_.tellp();
    out_.seekp(count_at_);
    put_u64(out_, rows_);
    out_.seekp(end);
  }
  out_.flush();
  if (!out_) throw std::runtime_error("writing the setpoint stream failed");
}

}  // namespace vepro::periph
