// The rules of SVG <style> sheets the importer applies: type, class and id selectors (compounds like
// `path.hole#a` and comma groups), cascaded by CSS specificity; anything else is reported as not applied.
#pragma once

#include <cstddef>
#include <deque>
#include <functional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace vepro::drawing::svg {

// One `name: value` of a rule; `offset` is where the value starts in the document, for error positions.
struct Declaration {
  std::string_view name, value;
  std::size_t offset = 0;
};

class StyleSheet {
 public:
  // Reports a rule or selector that is not applied, at a byte offset in the document.
  using NotApplied = std::function<void(std::size_t offset, const std::string& message)>;

  // Adds the rules of one sheet; `offset` is where `css` starts in the document.
  void add(std::string_view css, std::size_t offset, const NotApplied& not_applied);

  bool empty() const { return rules_.empty(); }

  // The declarations that apply to an element, lowest precedence first: by specificity (id > class > type),
  // later rules winning among equals. `classes` is the class attribute (whitespace-separated names).
  std::vector<const Declaration*> matching(std::string_view type, std::string_view id, std::string_view classes) const;

 private:
  struct Rule {
    std::string type;  // empty: any element
    std::string id;
    std::vector<std::string> classes;
    long specificity = 0;  // ids, classes, types as digits of base 1000
    std::size_t order = 0;
    std::size_t declarations = 0;  // index of its declarations in declarations_
  };

  std::deque<std::string> texts_;  // the sheets with comments blanked; the declarations view into them
  std::vector<std::vector<Declaration>> declarations_;
  std::vector<Rule> rules_;
  // Rules by the most selective part they need: an id, a class, a type, or nothing (universal).
  std::unordered_map<std::string, std::vector<std::size_t>> by_id_, by_class_, by_type_;
  std::vector<std::size_t> universal_;
};

}  // namespace vepro::drawing::svg
