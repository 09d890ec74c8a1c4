// A small, strict XML scanner for SVG: enough to locate the drawn <path> elements and report errors by line:col.
#include "svg_document.h"

#include <algorithm>
#include <array>
#include <optional>

namespace vepro::cases {
namespace {

constexpr std::array<std::string_view, 6> kHiddenContainers{"defs", "clipPath", "mask", "marker", "pattern", "symbol"};
constexpr std::array<std::string_view, 9> kRefusedElements{"rect",     "circle", "ellipse", "line", "polyline",
                                                           "polygon", "use",    "text",    "image"};

template <std::size_t N>
bool contains(const std::array<std::string_view, N>& list, std::string_view name) {
  return std::find(list.begin(), list.end(), name) != list.end();
}

// Names may carry a namespace prefix (svg:path); only the local part decides.
std::string_view local_name(std::string_view name) {
  const auto colon = name.find(':');
  return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

struct OpenElement {
  std::string_view name;
  std::size_t offset;
  bool hidden;  // inside a container whose content is not drawn
};

class Scanner {
 public:
  explicit Scanner(std::string_view text) : text_(text) {}

  std::vector<PathElement> scan() {
    while (pos_ < text_.size()) {
      if (text_[pos_] != '<') {
        ++pos_;
        continue;
      }
      if (starts_with("<!--")) {
        skip_past("-->", "comment");
      } else if (starts_with("<![CDATA[")) {
        skip_past("]]>", "CDATA section");
      } else if (starts_with("<?")) {
        skip_past("?>", "processing instruction");
      } else if (starts_with("<!")) {
        skip_declaration();
      } else if (starts_with("</")) {
        end_tag();
      } else {
        start_tag();
      }
    }
    if (!stack_.empty())
      fail(stack_.back().offset, "element <" + std::string(stack_.back().name) + "> is never closed");
    if (!seen_root_) fail(text_.size(), "no SVG element found");
    if (paths_.empty()) fail(text_.size(), "the document has no drawn <path> element with a d attribute");
    return std::move(paths_);
  }

 private:
  [[noreturn]] void fail(std::size_t offset, const std::string& what) const {
    throw SvgError(position_of(text_, offset), what);
  }
  bool starts_with(std::string_view s) const { return text_.substr(pos_).starts_with(s); }

  void skip_past(std::string_view terminator, const char* what) {
    const auto end = text_.find(terminator, pos_);
    if (end == std::string_view::npos) fail(pos_, std::string("unterminated ") + what);
    pos_ = end + terminator.size();
  }

  // <!DOCTYPE ...> with an optional [internal subset].
  void skip_declaration() {
    const std::size_t start = pos_;
    int depth = 0;
    for (++pos_; pos_ < text_.size(); ++pos_) {
      const char c = text_[pos_];
      if (c == '[') ++depth;
      if (c == ']') --depth;
      if (c == '>' && depth <= 0) {
        ++pos_;
        return;
      }
    }
    fail(start, "unterminated <! declaration");
  }

  std::string_view name() {
    const std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_]) && text_[pos_] != '>' && text_[pos_] != '/' &&
           text_[pos_] != '=' && text_[pos_] != '<' && text_[pos_] != '"' && text_[pos_] != '\'')
      ++pos_;
    if (pos_ == start) fail(start, "expected a name");
    return text_.substr(start, pos_ - start);
  }

  void skip_space() {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
  }

  void expect(char c, const char* context) {
    if (pos_ >= text_.size() || text_[pos_] != c)
      fail(pos_, std::string("expected '") + c + "' " + context);
    ++pos_;
  }

  void end_tag() {
    const std::size_t start = pos_;
    pos_ += 2;
    const std::string_view closing = name();
    skip_space();
    expect('>', "to end the closing tag");
    if (stack_.empty()) fail(start, "closing tag </" + std::string(closing) + "> without an open element");
    const OpenElement& open = stack_.back();
    if (open.name != closing) {
      const SourcePosition at = position_of(text_, open.offset);
      fail(start, "closing tag </" + std::string(closing) + "> does not match <" + std::string(open.name) +
                      "> opened at " + std::to_string(at.line) + ":" + std::to_string(at.column));
    }
    stack_.pop_back();
  }

  void start_tag() {
    const std::size_t start = pos_;
    ++pos_;
    const std::string_view element = name();
    const std::string_view local = local_name(element);
    if (stack_.empty()) {
      if (seen_root_) fail(start, "content after the root element");
      if (local != "svg") fail(start, "not an SVG document: the root element is <" + std::string(element) + ">");
      seen_root_ = true;
    }
    const bool hidden = (!stack_.empty() && stack_.back().hidden) || contains(kHiddenContainers, local);
    if (!hidden && contains(kRefusedElements, local))
      fail(start, "<" + std::string(element) + "> is not supported: convert shapes and text to paths");

    std::optional<PathElement> d;
    bool self_closing = false;
    while (true) {
      skip_space();
      if (pos_ >= text_.size()) fail(start, "unterminated tag <" + std::string(element) + ">");
      if (text_[pos_] == '>') {
        ++pos_;
        break;
      }
      if (starts_with("/>")) {
        pos_ += 2;
        self_closing = true;
        break;
      }
      const std::size_t attribute_offset = pos_;
      const std::string_view attribute = name();
      skip_space();
      expect('=', "after an attribute name");
      skip_space();
      if (pos_ >= text_.size() || (text_[pos_] != '"' && text_[pos_] != '\''))
        fail(pos_, "attribute value must be quoted");
      const char quote = text_[pos_++];
      const std::size_t value_start = pos_;
      const auto value_end = text_.find(quote, pos_);
      if (value_end == std::string_view::npos) fail(value_start - 1, "unterminated attribute value");
      const std::string_view value = text_.substr(value_start, value_end - value_start);
      if (const auto lt = value.find('<'); lt != std::string_view::npos)
        fail(value_start + lt, "'<' inside an attribute value");
      pos_ = value_end + 1;
      if (hidden) continue;
      if (attribute == "transform")
        fail(attribute_offset, "transform attributes are not supported: apply the transforms to the paths first");
      if (local == "path" && attribute == "d") {
        if (const auto amp = value.find('&'); amp != std::string_view::npos)
          fail(value_start + amp, "entity references in path data are not supported");
        d = PathElement{value, value_start};
      }
    }
    if (d) paths_.push_back(*d);
    if (!self_closing) stack_.push_back({element, start, hidden});
  }

  std::string_view text_;
  std::size_t pos_ = 0;
  std::vector<OpenElement> stack_;
  std::vector<PathElement> paths_;
  bool seen_root_ = false;
};

}  // namespace

SourcePosition position_of(std::string_view text, std::size_t offset) {
  SourcePosition where;
  offset = std::min(offset, text.size());
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++where.line;
      where.column = 1;
    } else {
      ++where.column;
    }
  }
  return where;
}

std::vector<PathElement> find_paths(std::string_view svg) { return Scanner(svg).scan(); }

}  // namespace vepro::cases
