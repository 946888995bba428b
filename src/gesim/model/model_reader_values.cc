// YAML values read with their diagnostics: names, numbers and expressions, lists, maps with
// their allowed keys, section items. Every schema's sections are made of these.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "gesim/core/text.h"
#include "gesim/model/expression.h"
#include "gesim/model/model_reader_internal.h"
#include "gesim/model/structure_report.h"

namespace gesim::model::internal {

Location Where(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.line < 0) return {};
  return {mark.line + 1, mark.column + 1};
}

std::string Describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    default:
      return "empty";
  }
}

// A number written plainly (YAML int or float, .inf, .nan); nullopt for anything else, which is
// then read as an expression. Parsed with from_chars so that the value is exact and
// locale-independent.
std::optional<double> PlainNumber(std::string s) {
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  std::string lower = s;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](char c) {
    return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  });
  if (lower == ".inf") return std::numeric_limits<double>::infinity();
  if (lower == "-.inf") return -std::numeric_limits<double>::infinity();
  if (lower == ".nan") return std::numeric_limits<double>::quiet_NaN();
  size_t i = 0;
  if (i < s.size() && s[i] == '-') ++i;
  const size_t mantissa = i;
  bool digits = false;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, digits = true;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, digits = true;
  }
  if (!digits || i == mantissa) return std::nullopt;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    bool exponent = false;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, exponent = true;
    if (!exponent) return std::nullopt;
  }
  if (i != s.size()) return std::nullopt;
  double v = 0.0;
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  // Out of range (1e999) gives the infinity it overflows to; the check then reports it.
  if (ec == std::errc::result_out_of_range) {
    return s[0] == '-' ? -std::numeric_limits<double>::infinity()
                       : std::numeric_limits<double>::infinity();
  }
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

void Reader::Error(const YAML::Node& at, const std::string& element, const std::string& message,
                   const std::string& hint) {
  diagnostics_.push_back(MakeDiagnostic(Where(at), element, message, hint));
}

Entries Reader::Map(const YAML::Node& map, const std::vector<std::string>& allowed,
                    const std::string& what, const std::string& element) {
  Entries entries;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key = it->first;
    const std::string k = key.IsScalar() ? key.Scalar() : std::string();
    if (!key.IsScalar()) {
      Error(key, element, "a key of " + what + " must be a plain word, not " + Describe(key),
            "allowed keys: " + Join(allowed));
      continue;
    }
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      Error(key, element, "unknown key '" + k + "' in " + what, "allowed keys: " + Join(allowed));
      continue;
    }
    if (entries.Find(k) != nullptr) {
      Error(key, element, "key '" + k + "' appears twice in " + what, "keep one '" + k + "'");
      continue;
    }
    entries.items.emplace_back(k, it->second);
  }
  return entries;
}

const YAML::Node* Reader::Require(const Entries& e, const YAML::Node& map, const std::string& key,
                                  const std::string& what, const std::string& element,
                                  const std::string& example) {
  const YAML::Node* v = e.Find(key);
  if (v == nullptr) {
    Error(map, element, what + " needs '" + key + "'", "add " + example);
  }
  return v;
}

std::optional<std::string> Reader::Text(const YAML::Node& n, const std::string& key,
                                        const std::string& element, const std::string& expected) {
  if (!n.IsScalar()) {
    Error(n, element, "'" + key + "' must be " + expected + ", not " + Describe(n),
          "write " + key + ": followed by " + expected);
    return std::nullopt;
  }
  return n.Scalar();
}

std::optional<std::string> Reader::Name(const YAML::Node& n, const std::string& key,
                                        const std::string& element, const std::string& expected) {
  std::optional<std::string> s = Text(n, key, element, expected);
  if (s && s->empty()) {
    Error(n, element, "'" + key + "' is empty", "write " + expected);
    return std::nullopt;
  }
  return s;
}

std::optional<double> Reader::ParameterValue(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::optional<Scalar> Reader::Number(const YAML::Node& n, const std::string& key,
                                     const std::string& element) {
  if (!n.IsScalar()) {
    Error(n, element, "'" + key + "' must be a number or an expression, not " + Describe(n),
          "write a number (1.5) or an expression of parameters (\"2*L1\")");
    return std::nullopt;
  }
  const std::string text = n.Scalar();
  Scalar s;
  s.where = Where(n);
  if (std::optional<double> v = PlainNumber(text)) {
    s.value = *v;
    return s;
  }
  ExpressionResult r = Evaluate(text, [this](const std::string& p) { return ParameterValue(p); });
  if (!r.ok()) {
    std::string hint = "write a number or an expression of the parameters defined above";
    const std::string prefix = "unknown parameter '";
    if (r.limit) {
      hint =
          "split the expression: give its parts names under parameters (expressions are "
          "limited to " +
          std::to_string(kMaxExpressionLength) + " characters and " +
          std::to_string(kMaxExpressionDepth) + " levels of nesting)";
    } else if (r.error.rfind(prefix, 0) == 0) {
      const std::string missing =
          r.error.substr(prefix.size(), r.error.find('\'', prefix.size()) - prefix.size());
      if (declared_.count(missing) != 0) {
        hint = "parameters are evaluated in order: define '" + missing + "' before it is used";
      } else {
        hint = "define '" + missing + "' under parameters, or fix the spelling";
      }
    }
    // A hostile expression can be 10 000 characters: quote only its start.
    const std::string quoted = text.size() > 60 ? text.substr(0, 57) + "..." : text;
    Error(n, element, "cannot evaluate " + key + " '" + quoted + "': " + r.error, hint);
    return std::nullopt;
  }
  s.value = r.value;
  s.text = text;
  return s;
}

std::optional<int> Reader::Integer(const YAML::Node& n, const std::string& key,
                                   const std::string& element, const std::string& example) {
  if (std::optional<int> v = WholeNumber<int>(n)) return v;
  Error(n, element, "'" + key + "' must be a whole number, not " + Describe(n),
        example.empty() ? "write an integer such as 3" : "write " + key + ": " + example);
  return std::nullopt;
}

std::optional<int> Reader::Axis(const YAML::Node& n, const std::string& element) {
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "x") return 0;
    if (s == "y") return 1;
    if (s == "z") return 2;
  }
  Error(n, element, "'axis' must be x, y or z, not " + Describe(n), "write axis: x, y or z");
  return std::nullopt;
}

std::optional<std::vector<std::string>> Reader::Names(const YAML::Node& n, const std::string& key,
                                                      const std::string& element, int count,
                                                      const std::string& what) {
  const std::string expected =
      (count >= 0 ? "a list of " + std::to_string(count) + " " : "a list of ") + what;
  if (!n.IsSequence() || (count >= 0 && n.size() != static_cast<size_t>(count))) {
    Error(n, element,
          "'" + key + "' must be " + expected + ", not " +
              (n.IsSequence() ? "a list of " + std::to_string(n.size()) : Describe(n)),
          "write " + key + ": [" + (count == 2 ? "A, B" : "A, B, ...") + "]");
    return std::nullopt;
  }
  std::vector<std::string> names;
  bool ok = true;
  for (const YAML::Node& item : n) {
    std::optional<std::string> s = Name(item, key, element, "a name");
    if (s) {
      names.push_back(*s);
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return names;
}

std::optional<std::vector<Scalar>> Reader::Numbers(const YAML::Node& n, const std::string& key,
                                                   const std::string& element, int count) {
  if (!n.IsSequence()) {
    Error(n, element, "'" + key + "' must be a list of numbers, not " + Describe(n),
          "write " + key + ": [1, 2, ...]");
    return std::nullopt;
  }
  if (count >= 0 && n.size() != static_cast<size_t>(count)) {
    Error(n, element,
          "'" + key + "' has " + std::to_string(n.size()) + " entries but the model's dimension" +
              " is " + std::to_string(count),
          "give " + std::to_string(count) + " coordinates, or change 'dimension'");
    return std::nullopt;
  }
  std::vector<Scalar> values;
  bool ok = true;
  for (const YAML::Node& item : n) {
    std::optional<Scalar> s = Number(item, key, element);
    if (s) {
      values.push_back(*s);
    } else {
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return values;
}

std::vector<YAML::Node> Reader::Items(const YAML::Node& n, const std::string& section,
                                      const std::string& example) {
  std::vector<YAML::Node> items;
  if (n.IsNull()) return items;
  if (!n.IsSequence()) {
    Error(n, "", "'" + section + "' must be a list, not " + Describe(n),
          "write each item on its own line: '  - " + example + "'");
    return items;
  }
  if (n.size() > kMaxElementsPerSection) {
    Error(n, "",
          "'" + section + "' has " + std::to_string(n.size()) + " items, more than the limit of " +
              std::to_string(kMaxElementsPerSection),
          "split the model, or model the repeated part with fewer elements "
          "(docs/model-format.md, Limits)");
    return items;
  }
  for (const YAML::Node& item : n) {
    if (!item.IsMap()) {
      Error(item, "", "an item of '" + section + "' must be a map, not " + Describe(item),
            "write '- " + example + "'");
      continue;
    }
    items.push_back(item);
  }
  return items;
}

std::string Reader::ElementName(const YAML::Node& map, const std::string& what,
                                const std::string& example) {
  for (auto it = map.begin(); it != map.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == "name") {
      return Name(it->second, "name", "", "a name").value_or("");
    }
  }
  Error(map, "", "a " + what + " needs a name", "write " + example);
  return "";
}

std::optional<Entries> Reader::SectionMap(const YAML::Node& n, const std::string& section,
                                          const std::vector<std::string>& keys,
                                          const std::string& example) {
  if (n.IsNull()) return std::nullopt;
  if (!n.IsMap()) {
    Error(n, section, "'" + section + "' must be a map, not " + Describe(n),
          "write " + section + ": " + example);
    return std::nullopt;
  }
  return Map(n, keys, section, section);
}

const YAML::Node* Reader::Key(const Entries& e, const std::string& key, KeyLocations& where) {
  const YAML::Node* v = e.Find(key);
  if (v != nullptr) where[key] = Where(*v);
  return v;
}

void Reader::IntegerKey(const Entries& e, const std::string& section, const std::string& key,
                        const std::string& example, KeyLocations& where, int& out) {
  if (const YAML::Node* v = Key(e, key, where)) {
    if (auto x = Integer(*v, key, section, example)) out = *x;
  }
}

void Reader::TextKey(const Entries& e, const std::string& section, const std::string& key,
                     const std::string& expected, KeyLocations& where, std::string& out) {
  if (const YAML::Node* v = Key(e, key, where)) {
    if (auto x = Text(*v, key, section, expected)) out = *x;
  }
}

std::vector<YAML::Node> Reader::ListKey(const Entries& e, const std::string& section,
                                        const std::string& key, const std::string& example,
                                        KeyLocations& where) {
  std::vector<YAML::Node> items;
  const YAML::Node* v = Key(e, key, where);
  if (v == nullptr) return items;
  if (!v->IsSequence()) {
    Error(*v, section, "'" + key + "' must be a list, not " + Describe(*v),
          "write " + key + ": " + example);
    return items;
  }
  for (const YAML::Node& item : *v) {
    where[key + "[" + std::to_string(items.size()) + "]"] = Where(item);
    items.push_back(item);
  }
  return items;
}

std::optional<std::vector<std::string>> Reader::TextList(
    const Entries& e, const std::string& section, const std::string& key,
    const std::string& expected, const std::string& example, KeyLocations& where) {
  if (e.Find(key) == nullptr) return std::nullopt;
  std::vector<std::string> out;
  bool ok = e.Find(key)->IsSequence();
  for (const YAML::Node& item : ListKey(e, section, key, example, where)) {
    if (item.IsScalar()) {
      out.push_back(item.Scalar());
      continue;
    }
    Error(item, section,
          "an entry of '" + key + "' must be " + expected + ", not " + Describe(item),
          "write " + key + ": " + example);
    ok = false;
  }
  if (!ok) return std::nullopt;
  return out;
}

}  // namespace gesim::model::internal
