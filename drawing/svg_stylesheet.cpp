// Parses <style> sheets into rules of simple selectors and finds the rules that apply to an element.
#include "svg_stylesheet.h"

#include "svg_attributes.h"

#include <algorithm>
#include <tuple>

namespace vepro::drawing::svg {
namespace {

bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f'; }

bool name_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' || c == '_' ||
         static_cast<unsigned char>(c) >= 0x80;
}

// Comments and the HTML comment tokens CSS allows around a sheet become spaces, so offsets stay those of the text.
void blank_comments(std::string& css) {
  for (std::size_t i = 0; i < css.size(); ++i) {
    if (css.compare(i, 2, "/*") == 0) {
      const std::size_t end = css.find("*/", i + 2);
      const std::size_t stop = end == std::string::npos ? css.size() : end + 2;
      std::fill(css.begin() + static_cast<std::ptrdiff_t>(i), css.begin() + static_cast<std::ptrdiff_t>(stop), ' ');
      i = stop - 1;
    } else if (css.compare(i, 4, "<!--") == 0) {
      std::fill_n(css.begin() + static_cast<std::ptrdiff_t>(i), 4, ' ');
    } else if (css.compare(i, 3, "-->") == 0) {
      std::fill_n(css.begin() + static_cast<std::ptrdiff_t>(i), 3, ' ');
    }
  }
}

// One past the '}' that closes the block opened at `open`, or the end of the text.
std::size_t block_end(std::string_view css, std::size_t open) {
  int depth = 0;
  for (std::size_t i = open; i < css.size(); ++i) {
    if (css[i] == '{') ++depth;
    else if (css[i] == '}' && --depth == 0) return i + 1;
  }
  return css.size();
}

std::string_view read_name(std::string_view s, std::size_t& at) {
  const std::size_t from = at;
  while (at < s.size() && name_char(s[at])) ++at;
  return s.substr(from, at - from);
}

}  // namespace

void StyleSheet::add(std::string_view css_text, std::size_t offset, const NotApplied& not_applied) {
  std::string& text = texts_.emplace_back(css_text);
  blank_comments(text);
  const std::string_view css = text;
  std::size_t i = 0;
  while (i < css.size()) {
    while (i < css.size() && space(css[i])) ++i;
    if (i >= css.size()) break;
    if (css[i] == '}') {  // a stray close brace
      ++i;
      continue;
    }
    const std::size_t brace = css.find('{', i);
    if (css[i] == '@') {  // at-rules: a statement up to ';' or a block
      std::size_t name_end = i + 1;
      const std::string_view name = read_name(css, name_end);
      const std::size_t semicolon = css.find(';', i);
      const std::size_t end = semicolon < brace ? semicolon + 1 : brace == std::string_view::npos ? css.size() : block_end(css, brace);
      if (name != "charset") {
        std::string message = "@";  // appended: GCC 12 warns falsely on "@" + std::string(...) (bug 105329)
        message.append(name).append(" rule is not applied: only plain rules of type, class and id selectors are");
        not_applied(offset + i, message);
      }
      i = end;
      continue;
    }
    if (brace == std::string_view::npos) {
      not_applied(offset + i, "CSS text without a '{' block is not applied");
      break;
    }
    const std::size_t end = block_end(css, brace);
    const std::size_t body_end = end > brace + 1 && css[end - 1] == '}' ? end - 1 : end;
    std::vector<Declaration> declarations;
    for (const auto& [name, value] : parse_style(css.substr(brace + 1, body_end - brace - 1)))
      declarations.push_back({name, value, offset + static_cast<std::size_t>(value.data() - css.data())});
    const std::size_t list = declarations_.size();
    declarations_.push_back(std::move(declarations));

    // The selector list: each comma-separated selector is a rule of its own.
    const std::string_view selectors = css.substr(i, brace - i);
    std::size_t from = 0;
    while (from <= selectors.size()) {
      const std::size_t comma = std::min(selectors.find(',', from), selectors.size());
      const std::string_view raw = selectors.substr(from, comma - from);
      const std::string_view selector = trim(raw);
      const std::size_t at = offset + i + from + static_cast<std::size_t>(selector.data() - raw.data());
      from = comma + 1;
      Rule rule;
      std::size_t k = 0;
      long ids = 0, classes = 0;
      if (k < selector.size() && selector[k] == '*') ++k;
      else rule.type = read_name(selector, k);
      bool simple = !selector.empty();
      while (simple && k < selector.size()) {
        const char kind = selector[k++];
        const std::string_view name = read_name(selector, k);
        if (name.empty() || (kind != '.' && kind != '#') || (kind == '#' && ids > 0)) {
          simple = false;
        } else if (kind == '.') {
          rule.classes.emplace_back(name), ++classes;
        } else {
          rule.id = name, ++ids;
        }
      }
      if (!simple) {
        std::string message = "selector '";
        message.append(selector).append("' is not applied: only type, class and id selectors (and comma groups of them) are");
        not_applied(at, message);
        continue;
      }
      rule.specificity = ids * 1'000'000 + classes * 1'000 + (rule.type.empty() ? 0 : 1);
      rule.order = rules_.size();
      rule.declarations = list;
      const std::size_t index = rules_.size();
      if (!rule.id.empty()) by_id_[rule.id].push_back(index);
      else if (!rule.classes.empty()) by_class_[rule.classes.front()].push_back(index);
      else if (!rule.type.empty()) by_type_[rule.type].push_back(index);
      else universal_.push_back(index);
      rules_.push_back(std::move(rule));
    }
    i = end;
  }
}

std::vector<const Declaration*> StyleSheet::matching(std::string_view type, std::string_view id, std::string_view classes) const {
  std::vector<std::string_view> names;
  for (std::size_t k = 0; k < classes.size();) {
    while (k < classes.size() && space(classes[k])) ++k;
    const std::size_t from = k;
    while (k < classes.size() && !space(classes[k])) ++k;
    if (k > from) names.push_back(classes.substr(from, k - from));
  }
  std::vector<std::size_t> candidates = universal_;
  const auto add = [&](const std::unordered_map<std::string, std::vector<std::size_t>>& index, std::string_view key) {
    if (key.empty()) return;
    if (const auto found = index.find(std::string(key)); found != index.end())
      candidates.insert(candidates.end(), found->second.begin(), found->second.end());
  };
  add(by_type_, type);
  add(by_id_, id);
  for (std::string_view name : names) add(by_class_, name);
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

  std::vector<const Rule*> matched;
  for (std::size_t index : candidates) {
    const Rule& rule = rules_[index];
    const bool classes_match = std::all_of(rule.classes.begin(), rule.classes.end(), [&](const std::string& c) {
      return std::find(names.begin(), names.end(), c) != names.end();
    });
    if ((rule.type.empty() || rule.type == type) && (rule.id.empty() || rule.id == id) && classes_match) matched.push_back(&rule);
  }
  std::sort(matched.begin(), matched.end(), [](const Rule* a, const Rule* b) {
    return std::tie(a->specificity, a->order) < std::tie(b->specificity, b->order);
  });
  std::vector<const Declaration*> out;
  for (const Rule* rule : matched)
    for (const Declaration& d : declarations_[rule->declarations]) out.push_back(&d);
  return out;
}

}  // namespace vepro::drawing::svg
