#include "gesim/model/model_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "gesim/core/error.h"
#include "gesim/core/text.h"
#include "gesim/model/expression.h"
#include "gesim/model/utf8.h"

namespace gesim::model {

namespace {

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

// A kind of element: its spelling in the file, its enum value and the keys it takes besides
// `name` and `kind`.
template <typename K>
struct KindSpec {
  const char* name;
  K kind;
  std::vector<std::string> keys;
};

using CKind = Constraint::Kind;
using DKind = Driver::Kind;
using OKind = Output::Kind;
using LType = MotionLaw::Type;

const std::vector<KindSpec<CKind>>& ConstraintKinds() {
  static const std::vector<KindSpec<CKind>> kinds = {
      {"distance", CKind::kDistance, {"points", "length"}},
      {"unit", CKind::kUnit, {"vector"}},
      {"dot", CKind::kDot, {"a", "b", "value", "angle"}},
      {"linear", CKind::kLinear, {"target", "base", "terms"}},
      {"spherical", CKind::kSpherical, {"points"}},
      {"revolute", CKind::kRevolute, {"points", "vectors"}},
      {"universal", CKind::kUniversal, {"points", "vectors"}},
      {"cylindrical", CKind::kCylindrical, {"points", "vectors", "normals"}},
      {"prismatic", CKind::kPrismatic, {"points", "vectors", "normals", "lock"}},
  };
  return kinds;
}

const std::vector<KindSpec<DKind>>& DriverKinds() {
  static const std::vector<KindSpec<DKind>> kinds = {
      {"coordinate", DKind::kCoordinate, {"point", "axis", "law"}},
      {"distance", DKind::kDistance, {"points", "law"}},
      {"angle", DKind::kAngle, {"a", "b", "axis", "law"}},
      {"orientation", DKind::kOrientation, {"vectors", "roll", "pitch", "yaw"}},
  };
  return kinds;
}

const std::vector<KindSpec<OKind>>& OutputKinds() {
  static const std::vector<KindSpec<OKind>> kinds = {
      {"distance", OKind::kDistance, {"points"}},
      {"coordinate", OKind::kCoordinate, {"point", "axis"}},
      {"angle", OKind::kAngle, {"a", "b"}},
  };
  return kinds;
}

const std::vector<KindSpec<LType>>& LawTypes() {
  static const std::vector<KindSpec<LType>> types = {
      {"constant", LType::kConstant, {"value"}},
      {"linear", LType::kLinear, {"value", "rate"}},
      {"harmonic", LType::kHarmonic, {"offset", "amplitude", "frequency", "phase"}},
      {"polynomial", LType::kPolynomial, {"coefficients"}},
      {"table", LType::kTable, {"t", "values"}},
  };
  return types;
}

template <typename K>
std::vector<std::string> KindNames(const std::vector<KindSpec<K>>& kinds) {
  std::vector<std::string> names;
  for (const auto& k : kinds) names.push_back(k.name);
  return names;
}

// The entries of a YAML map by key (first occurrence), with the key nodes for locations.
struct Entries {
  std::vector<std::pair<std::string, YAML::Node>> items;
  const YAML::Node* Find(const std::string& key) const {
    for (const auto& [k, v] : items) {
      if (k == key) return &v;
    }
    return nullptr;
  }
};

// Counts the values of a YAML text from the parser's events, without building the document, and
// stops at the first value past kMaxYamlValues: the document yaml-cpp builds costs about 0.5 KB
// a value, so a small file of "0," would otherwise take gigabytes. An alias counts as the values
// of what it names, so that a few lines of nested aliases cannot make the reader walk billions.
class ValueCounter : public YAML::EventHandler {
 public:
  struct TooMany {
    YAML::Mark mark;
  };

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    auto it = sizes_.find(anchor);
    Add(mark, it == sizes_.end() ? 1 : it->second);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string&) override {
    Leaf(mark, anchor);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    Open(mark, anchor);
  }
  void OnMapEnd() override { Close(); }

 private:
  void Add(const YAML::Mark& mark, std::size_t n) {
    count_ += n;
    if (count_ > kMaxYamlValues) throw TooMany{mark};
  }
  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Add(mark, 1);
    if (anchor != YAML::NullAnchor) sizes_[anchor] = 1;
  }
  void Open(const YAML::Mark& mark, YAML::anchor_t anchor) {
    Add(mark, 1);
    open_.push_back({anchor, count_ - 1});
  }
  void Close() {
    if (open_.empty()) return;
    const auto [anchor, start] = open_.back();
    open_.pop_back();
    if (anchor != YAML::NullAnchor) sizes_[anchor] = count_ - start;
  }

  std::size_t count_ = 0;
  std::map<YAML::anchor_t, std::size_t> sizes_;
  std::vector<std::pair<YAML::anchor_t, std::size_t>> open_;
};

// The limits of the format that bound what reading costs (docs/model-format.md, "Limits"):
// the size, UTF-8, and the number of YAML values, checked in that order, each before anything
// that costs more than the text's length. The first one exceeded, or nullopt.
std::optional<Diagnostic> OverTheLimits(const std::string& text) {
  if (text.size() > kMaxModelFileBytes) {
    Diagnostic d;
    d.message = "the model file is larger than the limit of " +
                std::to_string(kMaxModelFileBytes >> 20) + " MiB";
    d.hint =
        "a model file this large is not a model gesim can run; check that this is the "
        "file you meant (docs/model-format.md, Limits)";
    return d;
  }
  if (const std::size_t bad = FirstInvalidUtf8(text); bad != text.size()) {
    Diagnostic d;
    d.line = 1;
    d.column = 1;
    for (std::size_t i = 0; i < bad; ++i) {
      if (text[i] == '\n') {
        ++d.line;
        d.column = 1;
      } else if ((static_cast<unsigned char>(text[i]) & 0xC0) != 0x80) {
        ++d.column;  // columns count characters, not the bytes of one
      }
    }
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[bad]));
    d.message = std::string("the byte ") + byte + " is not UTF-8 text";
    d.hint =
        "model files are UTF-8 (names and descriptions go into JSON results, which "
        "are UTF-8 only): save the file as UTF-8, or remove the character";
    return d;
  }
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    ValueCounter counter;
    parser.HandleNextDocument(counter);
  } catch (const ValueCounter::TooMany& e) {
    Diagnostic d;
    d.line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
    d.column = e.mark.column >= 0 ? e.mark.column + 1 : 0;
    d.message = "the model file holds more than " + std::to_string(kMaxYamlValues) +
                " YAML values (numbers, names, lists and maps, an alias counting as what it "
                "names); this one is the first past the limit";
    d.hint =
        "a model this large is not one gesim can check in bounded time and memory; "
        "split it, or check that this is the file you meant (docs/model-format.md, "
        "Limits)";
    return d;
  } catch (const YAML::Exception&) {
    // Malformed: YAML::Load reports it with its line.
  }
  return std::nullopt;
}

class Reader {
 public:
  explicit Reader(const ParameterOverrides& overrides) : overrides_(overrides) {}

  ReadResult Read(const std::string& text) {
    std::optional<YAML::Node> parsed = Parse(text);
    if (!parsed) return Finish();
    const YAML::Node& root = *parsed;
    if (!root.IsMap()) {
      Error(root, "", "a model file must be a YAML map of sections, not " + Describe(root),
            "start the file with 'gesim: 1' followed by the sections (points, constraints, ...)");
      return Finish();
    }
    ReadRoot(root);
    return Finish();
  }

  // One item of an element section, read by that section's member as if it were the only item
  // of the section in a file with `context`'s dimension, kind and parameters.
  ReadResult ReadElement(const Model& context, const std::string& section,
                         const std::string& text) {
    const Section* found = nullptr;
    for (const Section& s : Sections()) {
      if (s.key == section && ElementSection(s.key)) found = &s;
    }
    if (found == nullptr) {
      throw gesim::Error("ReadElementText: '" + section + "' is not a section of elements (a bug)");
    }
    std::optional<YAML::Node> item = Parse(text);
    if (!item) return Finish();
    model_.dimension = context.dimension;
    model_.scenario = context.scenario;
    synthetic_ = context.is_synthetic();
    for (const Parameter& p : context.parameters) {
      declared_.insert(p.name);
      values_.emplace(p.name, p.value.value);
    }
    YAML::Node items(YAML::NodeType::Sequence);
    items.push_back(*item);
    (this->*found->read)(items);
    return Finish();
  }

 private:
  // A top-level section: its key and the member that reads its value. Sections are read in the
  // order of this table, whatever their order in the file, so that `dimension` and `parameters`
  // are known before the elements that use them. A new section is one more row and one member.
  struct Section {
    const char* key;
    void (Reader::*read)(const YAML::Node& value);
  };

  static const std::vector<Section>& Sections() {
    static const std::vector<Section> sections = {
        {"gesim", &Reader::ReadVersion},           {"name", &Reader::ReadName},
        {"description", &Reader::ReadDescription}, {"dimension", &Reader::ReadDimension},
        {"parameters", &Reader::ReadParameters},   {"points", &Reader::ReadPoints},
        {"vectors", &Reader::ReadVectors},         {"constraints", &Reader::ReadConstraints},
        {"drivers", &Reader::ReadDrivers},         {"groups", &Reader::ReadGroups},
        {"connections", &Reader::ReadConnections}, {"outputs", &Reader::ReadOutputs},
        {"settings", &Reader::ReadSettings},       {"scenario", &Reader::ReadScenario},
        {"scripts", &Reader::ReadScripts},         {"config", &Reader::ReadConfig},
    };
    return sections;
  }

  static bool ElementSection(const std::string& key) {
    for (const char* k : {"parameters", "points", "vectors", "constraints", "drivers", "groups",
                          "connections", "outputs"}) {
      if (key == k) return true;
    }
    return false;
  }

  // The YAML document of `text`, or nullopt with the diagnostic (over the limits, malformed).
  std::optional<YAML::Node> Parse(const std::string& text) {
    if (std::optional<Diagnostic> refused = OverTheLimits(text)) {
      diagnostics_.push_back(std::move(*refused));
      return std::nullopt;
    }
    try {
      return YAML::Load(text);
    } catch (const YAML::Exception& e) {
      Diagnostic d;
      d.line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
      d.column = e.mark.column >= 0 ? e.mark.column + 1 : 0;
      d.message = "malformed YAML: " + e.msg;
      d.hint = "fix the syntax at this line and column (indentation, brackets, quotes)";
      diagnostics_.push_back(d);
      return std::nullopt;
    }
  }

  ReadResult Finish() {
    // File order; problems without a line (an unused override) last.
    std::stable_sort(diagnostics_.begin(), diagnostics_.end(),
                     [](const Diagnostic& a, const Diagnostic& b) {
                       auto key = [](const Diagnostic& d) {
                         return d.line > 0 ? d.line : std::numeric_limits<int>::max();
                       };
                       return key(a) < key(b);
                     });
    ReadResult result;
    result.model = std::move(model_);
    result.diagnostics = std::move(diagnostics_);
    return result;
  }

  void Error(const YAML::Node& at, const std::string& element, const std::string& message,
             const std::string& hint) {
    Diagnostic d;
    const Location where = Where(at);
    d.line = where.line;
    d.column = where.column;
    d.element = element;
    d.message = message;
    d.hint = hint;
    diagnostics_.push_back(std::move(d));
  }

  // Checks the keys of a map against `allowed` (unknown and repeated keys are diagnostics) and
  // returns its entries. `what` names the map in messages ("distance constraint").
  Entries Map(const YAML::Node& map, const std::vector<std::string>& allowed,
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

  // The value of a required key; a diagnostic at the map when it is absent.
  const YAML::Node* Require(const Entries& e, const YAML::Node& map, const std::string& key,
                            const std::string& what, const std::string& element,
                            const std::string& example) {
    const YAML::Node* v = e.Find(key);
    if (v == nullptr) {
      Error(map, element, what + " needs '" + key + "'", "add " + example);
    }
    return v;
  }

  // --- values -----------------------------------------------------------------------------

  std::optional<std::string> Text(const YAML::Node& n, const std::string& key,
                                  const std::string& element, const std::string& expected) {
    if (!n.IsScalar()) {
      Error(n, element, "'" + key + "' must be " + expected + ", not " + Describe(n),
            "write " + key + ": followed by " + expected);
      return std::nullopt;
    }
    return n.Scalar();
  }

  std::optional<std::string> Name(const YAML::Node& n, const std::string& key,
                                  const std::string& element, const std::string& expected) {
    std::optional<std::string> s = Text(n, key, element, expected);
    if (s && s->empty()) {
      Error(n, element, "'" + key + "' is empty", "write " + expected);
      return std::nullopt;
    }
    return s;
  }

  std::optional<double> ParameterValue(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) return std::nullopt;
    return it->second;
  }

  std::optional<Scalar> Number(const YAML::Node& n, const std::string& key,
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

  // `example`, when given, is the value the hint suggests ("write dimT: 12").
  std::optional<int> Integer(const YAML::Node& n, const std::string& key,
                             const std::string& element, const std::string& example = "") {
    int v = 0;
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
      if (ec == std::errc() && end == s.data() + s.size() && !s.empty()) return v;
    }
    Error(n, element, "'" + key + "' must be a whole number, not " + Describe(n),
          example.empty() ? "write an integer such as 3" : "write " + key + ": " + example);
    return std::nullopt;
  }

  std::optional<int> Axis(const YAML::Node& n, const std::string& element) {
    if (n.IsScalar()) {
      const std::string& s = n.Scalar();
      if (s == "x") return 0;
      if (s == "y") return 1;
      if (s == "z") return 2;
    }
    Error(n, element, "'axis' must be x, y or z, not " + Describe(n), "write axis: x, y or z");
    return std::nullopt;
  }

  // A list of names; `count` < 0 takes any length.
  std::optional<std::vector<std::string>> Names(const YAML::Node& n, const std::string& key,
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

  std::optional<std::vector<Scalar>> Numbers(const YAML::Node& n, const std::string& key,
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

  // A vector name, or [from, to] for the point difference to - from.
  std::optional<Operand> ReadOperand(const YAML::Node& n, const std::string& key,
                                     const std::string& element) {
    Operand op;
    if (n.IsScalar() && !n.Scalar().empty()) {
      op.vector = n.Scalar();
      return op;
    }
    if (n.IsSequence() && n.size() == 2 && n[0].IsScalar() && n[1].IsScalar() &&
        !n[0].Scalar().empty() && !n[1].Scalar().empty()) {
      op.from = n[0].Scalar();
      op.to = n[1].Scalar();
      return op;
    }
    Error(n, element,
          "'" + key + "' must be a vector name or [FROM, TO] (two points), not " + Describe(n),
          "write " + key + ": u (a vector) or " + key + ": [A, B] (the vector from A to B)");
    return std::nullopt;
  }

  std::optional<MotionLaw> Law(const YAML::Node& n, const std::string& key,
                               const std::string& element) {
    const std::string example = "{type: linear, value: 0, rate: 1}";
    if (!n.IsMap()) {
      Error(n, element, "'" + key + "' must be a motion law map, not " + Describe(n),
            "write " + key + ": " + example);
      return std::nullopt;
    }
    MotionLaw law;
    law.where = Where(n);
    // A copy: yaml-cpp's iterator yields temporaries, so a pointer into one would dangle.
    std::optional<YAML::Node> type_copy;
    for (auto it = n.begin(); it != n.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == "type") type_copy = it->second;
    }
    const YAML::Node* type_node = type_copy ? &*type_copy : nullptr;
    std::vector<std::string> types = KindNames(LawTypes());
    if (type_node == nullptr || !type_node->IsScalar()) {
      Error(n, element, "the motion law '" + key + "' needs a 'type'",
            "add type: one of " + Join(types));
      return std::nullopt;
    }
    const std::string type = type_node->Scalar();
    auto spec = std::find_if(LawTypes().begin(), LawTypes().end(),
                             [&](const auto& k) { return type == k.name; });
    if (spec == LawTypes().end()) {
      Error(*type_node, element, "unknown motion law type '" + type + "'",
            "use one of " + Join(types));
      return std::nullopt;
    }
    law.type = spec->kind;
    std::vector<std::string> allowed = {"type"};
    allowed.insert(allowed.end(), spec->keys.begin(), spec->keys.end());
    const std::string what = type + " law '" + key + "'";
    Entries e = Map(n, allowed, what, element);
    const size_t errors = diagnostics_.size();
    auto scalar = [&](const std::string& k, Scalar& out, bool required) {
      const YAML::Node* v =
          required ? Require(e, n, k, "a " + what, element, k + ": NUMBER") : e.Find(k);
      if (v == nullptr) return;
      if (std::optional<Scalar> s = Number(*v, k, element)) out = *s;
    };
    auto list = [&](const std::string& k, std::vector<Scalar>& out) {
      const YAML::Node* v = Require(e, n, k, "a " + what, element, k + ": [...]");
      if (v == nullptr) return;
      if (auto s = Numbers(*v, k, element, -1)) out = *s;
    };
    switch (law.type) {
      case LType::kConstant:
        scalar("value", law.value, true);
        break;
      case LType::kLinear:
        scalar("value", law.value, true);
        scalar("rate", law.rate, true);
        break;
      case LType::kHarmonic:
        // offset and phase default to 0: a plain sine is the common case.
        law.offset = 0.0;
        law.phase = 0.0;
        scalar("offset", law.offset, false);
        scalar("amplitude", law.amplitude, true);
        scalar("frequency", law.frequency, true);
        scalar("phase", law.phase, false);
        break;
      case LType::kPolynomial:
        list("coefficients", law.coefficients);
        break;
      case LType::kTable:
        list("t", law.times);
        list("values", law.values);
        break;
    }
    if (diagnostics_.size() != errors) return std::nullopt;
    return law;
  }

  // --- sections -----------------------------------------------------------------------------

  void ReadRoot(const YAML::Node& root) {
    std::vector<std::string> keys;
    for (const Section& s : Sections()) keys.push_back(s.key);
    Entries e = Map(root, keys, "the model file", "");
    synthetic_ = e.Find("scenario") != nullptr;
    // Names of every parameter, so that a use before the definition gets a precise hint.
    if (const YAML::Node* params = e.Find("parameters"); params && params->IsSequence()) {
      for (const YAML::Node& p : *params) {
        if (p.IsMap() && p["name"] && p["name"].IsScalar()) declared_.insert(p["name"].Scalar());
      }
    }
    for (const Section& s : Sections()) {
      if (const YAML::Node* v = e.Find(s.key)) (this->*s.read)(*v);
    }
    if (e.Find("gesim") == nullptr) {
      Error(root, "", "the format version is missing",
            "add 'gesim: " + std::to_string(kFormatVersion) + "' as the first line");
    }
    for (const auto& [name, value] : overrides_) {
      if (used_overrides_.count(name) != 0) continue;
      Diagnostic d;
      d.element = name;
      d.message = "the model has no parameter '" + name + "' to set";
      std::vector<std::string> names;
      for (const Parameter& p : model_.parameters) names.push_back(p.name);
      d.hint = names.empty() ? "the model has no parameters" : "its parameters are: " + Join(names);
      diagnostics_.push_back(d);
    }
  }

  void ReadVersion(const YAML::Node& n) {
    std::optional<int> v = Integer(n, "gesim", "");
    if (!v) return;
    model_.format_version = *v;
    if (*v != kFormatVersion) {
      Error(n, "", "unsupported format version " + std::to_string(*v),
            "this gesim reads format version " + std::to_string(kFormatVersion) +
                "; write 'gesim: " + std::to_string(kFormatVersion) + "'");
    }
  }

  void ReadName(const YAML::Node& n) {
    if (auto s = Text(n, "name", "", "a name")) model_.name = *s;
  }

  void ReadDescription(const YAML::Node& n) {
    if (n.IsNull()) return;
    if (auto s = Text(n, "description", "", "text")) model_.description = *s;
  }

  void ReadDimension(const YAML::Node& n) {
    model_.dimension_where = Where(n);
    if (auto v = Integer(n, "dimension", "")) model_.dimension = *v;
  }

  // The coordinate count arrays must have; -1 (any) when the dimension itself is wrong, which
  // the coherence check reports once instead of at every point.
  int Dimension() const {
    return model_.dimension == 2 || model_.dimension == 3 ? model_.dimension : -1;
  }

  // The items of a section that must be a list of maps; `example` shows one item.
  std::vector<YAML::Node> Items(const YAML::Node& n, const std::string& section,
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
            "'" + section + "' has " + std::to_string(n.size()) +
                " items, more than the limit of " + std::to_string(kMaxElementsPerSection),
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

  // The element's name; a diagnostic when it is missing.
  std::string ElementName(const YAML::Node& map, const std::string& what,
                          const std::string& example) {
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == "name") {
        return Name(it->second, "name", "", "a name").value_or("");
      }
    }
    Error(map, "", "a " + what + " needs a name", "write " + example);
    return "";
  }

  // Kind lookup shared by constraints, drivers and outputs.
  template <typename K>
  const KindSpec<K>* Kind(const YAML::Node& map, const std::vector<KindSpec<K>>& kinds,
                          const std::string& what, const std::string& element) {
    for (auto it = map.begin(); it != map.end(); ++it) {
      if (!(it->first.IsScalar() && it->first.Scalar() == "kind")) continue;
      const YAML::Node v = it->second;
      if (v.IsScalar()) {
        for (const auto& k : kinds) {
          if (v.Scalar() == k.name) return &k;
        }
      }
      Error(v, element, "unknown " + what + " kind " + Describe(v),
            "kinds are: " + Join(KindNames(kinds)));
      return nullptr;
    }
    Error(map, element, "a " + what + " needs a 'kind'",
          "add kind: one of " + Join(KindNames(kinds)));
    return nullptr;
  }

  template <typename K>
  static std::vector<std::string> KeysOf(const KindSpec<K>& spec) {
    std::vector<std::string> keys = {"name", "kind"};
    keys.insert(keys.end(), spec.keys.begin(), spec.keys.end());
    return keys;
  }

  void ReadParameters(const YAML::Node& n) {
    for (const YAML::Node& item : Items(n, "parameters", "{name: L1, value: 1.0}")) {
      Parameter p;
      p.where = Where(item);
      p.name = ElementName(item, "parameter", "{name: L1, value: 1.0}");
      Entries e = Map(item, {"name", "value"}, "a parameter", p.name);
      if (!p.name.empty() && (!IsIdentifier(p.name) || IsReservedName(p.name))) {
        Error(item, p.name,
              IsIdentifier(p.name) ? "'" + p.name + "' is a reserved name of expressions"
                                   : "a parameter name must be a word usable in expressions",
              "use letters, digits and '_', starting with a letter, and not pi, deg or a "
              "function name");
      }
      const YAML::Node* v = Require(e, item, "value", "a parameter", p.name, "value: 1.0");
      if (auto it = overrides_.find(p.name); it != overrides_.end()) {
        // The override replaces what the file says; it is saved as its plain value.
        p.value = Scalar(it->second);
        if (v) p.value.where = Where(*v);
        used_overrides_.insert(p.name);
      } else if (v) {
        if (auto s = Number(*v, "value", p.name)) p.value = *s;
      }
      if (!p.name.empty() && values_.count(p.name) == 0) values_[p.name] = p.value.value;
      model_.parameters.push_back(std::move(p));
    }
  }

  void ReadPointList(const YAML::Node& n, const std::string& section, const std::string& what,
                     std::vector<Point>& out) {
    const std::string example = "{name: A, fixed: [0, 0, 0]} or {name: B, at: [1, 0, 0]}";
    for (const YAML::Node& item : Items(n, section, example)) {
      Point p;
      p.where = Where(item);
      p.name = ElementName(item, what, example);
      Entries e = Map(item, {"name", "fixed", "at"}, "a " + what, p.name);
      const YAML::Node* fixed = e.Find("fixed");
      const YAML::Node* at = e.Find("at");
      if ((fixed == nullptr) == (at == nullptr)) {
        Error(item, p.name,
              fixed ? "a " + what + " is either fixed or an unknown, not both"
                    : "a " + what + " needs its coordinates",
              "write fixed: [...] for a constant, or at: [...] for an unknown and its initial "
              "guess");
      } else {
        p.fixed = fixed != nullptr;
        if (auto v = Numbers(fixed ? *fixed : *at, fixed ? "fixed" : "at", p.name, Dimension())) {
          p.at = *v;
        }
      }
      out.push_back(std::move(p));
    }
  }

  void ReadPoints(const YAML::Node& n) { ReadPointList(n, "points", "point", model_.points); }
  void ReadVectors(const YAML::Node& n) { ReadPointList(n, "vectors", "vector", model_.vectors); }

  void ReadConstraints(const YAML::Node& n) {
    const std::string example = "{name: c1, kind: distance, points: [A, B], length: 1}";
    for (const YAML::Node& item : Items(n, "constraints", example)) {
      Constraint c;
      c.where = Where(item);
      c.name = ElementName(item, "constraint", example);
      const KindSpec<CKind>* spec = Kind(item, ConstraintKinds(), "constraint", c.name);
      if (spec == nullptr) {
        model_.constraints.push_back(std::move(c));
        continue;
      }
      c.kind = spec->kind;
      const std::string what = std::string("a ") + spec->name + " constraint";
      Entries e = Map(item, KeysOf(*spec), what, c.name);
      auto req = [&](const std::string& key, const std::string& ex) {
        return Require(e, item, key, what, c.name, ex);
      };
      auto names = [&](const std::string& key, int count, const std::string& kind_of,
                       std::vector<std::string>& out, bool required) {
        const YAML::Node* v = required ? req(key, key + ": [...]") : e.Find(key);
        if (v == nullptr) return;
        if (auto s = Names(*v, key, c.name, count, kind_of)) out = *s;
      };
      auto operand = [&](const std::string& key, Operand& out) {
        if (const YAML::Node* v = req(key, key + ": u or " + key + ": [A, B]")) {
          if (auto op = ReadOperand(*v, key, c.name)) out = *op;
        }
      };
      switch (c.kind) {
        case CKind::kDistance:
          names("points", 2, "point names", c.points, true);
          if (const YAML::Node* v = req("length", "length: 1.0")) {
            if (auto s = Number(*v, "length", c.name)) c.length = *s;
          }
          break;
        case CKind::kUnit:
          if (const YAML::Node* v = req("vector", "vector: u")) {
            if (auto s = Name(*v, "vector", c.name, "a vector name")) c.vectors = {*s};
          }
          break;
        case CKind::kDot:
          ReadDot(item, e, c, operand);
          break;
        case CKind::kLinear:
          ReadLinear(item, e, c);
          break;
        case CKind::kSpherical:
          names("points", 2, "point names", c.points, true);
          break;
        case CKind::kRevolute:
          names("points", 2, "point names", c.points, true);
          names("vectors", 2, "vector names", c.vectors, false);
          break;
        case CKind::kUniversal:
          names("points", 2, "point names", c.points, true);
          names("vectors", 2, "vector names", c.vectors, true);
          break;
        case CKind::kCylindrical:
        case CKind::kPrismatic:
          names("points", 2, "point names", c.points, true);
          names("vectors", 2, "vector names", c.vectors, true);
          names("normals", -1, "vector names", c.normals, true);
          if (c.kind == CKind::kPrismatic) names("lock", 2, "vector names", c.lock, true);
          break;
      }
      model_.constraints.push_back(std::move(c));
    }
  }

  template <typename F>
  void ReadDot(const YAML::Node& item, const Entries& e, Constraint& c, F&& operand) {
    operand("a", c.a);
    operand("b", c.b);
    const YAML::Node* value = e.Find("value");
    const YAML::Node* angle = e.Find("angle");
    if ((value == nullptr) == (angle == nullptr)) {
      Error(item, c.name,
            value ? "a dot constraint takes 'value' or 'angle', not both"
                  : "a dot constraint needs 'value' (the dot product) or 'angle'",
            "write value: 0 (perpendicular), or angle: \"pi/3\" between two vectors");
      return;
    }
    if (value) {
      if (auto s = Number(*value, "value", c.name)) c.value = *s;
      return;
    }
    if (!c.a.is_vector() || !c.b.is_vector()) {
      Error(*angle, c.name, "'angle' is only meaningful between two unit vectors",
            "use value: (the dot product) when an operand is a point difference");
      return;
    }
    if (auto s = Number(*angle, "angle", c.name)) {
      // Stored as the dot product it prescribes; the text keeps the angle readable on saving.
      char buffer[64];
      auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, s->value);
      const std::string angle_text =
          s->text.empty() ? std::string(buffer, ec == std::errc() ? end : buffer) : s->text;
      c.value = Scalar(std::cos(s->value), "cos(" + angle_text + ")");
      c.value.where = s->where;
    }
  }

  void ReadLinear(const YAML::Node& item, const Entries& e, Constraint& c) {
    const std::string what = "a linear constraint";
    if (const YAML::Node* v = Require(e, item, "target", what, c.name, "target: B")) {
      if (auto s = Name(*v, "target", c.name, "a point or vector name")) c.target = *s;
    }
    if (const YAML::Node* v = e.Find("base")) {
      if (auto s = Name(*v, "base", c.name, "a point or vector name")) c.base = *s;
    }
    const YAML::Node* terms =
        Require(e, item, "terms", what, c.name, "terms: [[b1, u], [0.5, [P, Q]]]");
    if (terms == nullptr) return;
    const std::string hint =
        "write terms: [[COEFFICIENT, OPERAND], ...], OPERAND a vector or [FROM, TO]";
    if (!terms->IsSequence()) {
      Error(*terms, c.name, "'terms' must be a list, not " + Describe(*terms), hint);
      return;
    }
    for (const YAML::Node& t : *terms) {
      if (!t.IsSequence() || t.size() != 2) {
        Error(t, c.name, "a term must be a pair [COEFFICIENT, OPERAND], not " + Describe(t), hint);
        continue;
      }
      std::optional<Scalar> k = Number(t[0], "a term's coefficient", c.name);
      std::optional<Operand> op = ReadOperand(t[1], "a term's operand", c.name);
      if (k && op) {
        c.coefficients.push_back(*k);
        c.terms.push_back(*op);
      }
    }
  }

  void ReadDrivers(const YAML::Node& n) {
    const std::string example =
        "{name: d1, kind: coordinate, point: P, axis: x, law: {type: constant, value: 0}}";
    for (const YAML::Node& item : Items(n, "drivers", example)) {
      Driver d;
      d.where = Where(item);
      d.name = ElementName(item, "driver", example);
      const KindSpec<DKind>* spec = Kind(item, DriverKinds(), "driver", d.name);
      if (spec == nullptr) {
        model_.drivers.push_back(std::move(d));
        continue;
      }
      d.kind = spec->kind;
      const std::string what = std::string("a ") + spec->name + " driver";
      Entries e = Map(item, KeysOf(*spec), what, d.name);
      auto req = [&](const std::string& key, const std::string& ex) {
        return Require(e, item, key, what, d.name, ex);
      };
      auto law = [&](const std::string& key, MotionLaw& out) {
        if (const YAML::Node* v = req(key, key + ": {type: constant, value: 0}")) {
          if (auto l = Law(*v, key, d.name)) out = *l;
        }
      };
      auto operand = [&](const std::string& key, Operand& out) {
        if (const YAML::Node* v = req(key, key + ": u or " + key + ": [A, B]")) {
          if (auto op = ReadOperand(*v, key, d.name)) out = *op;
        }
      };
      switch (d.kind) {
        case DKind::kCoordinate:
          if (const YAML::Node* v = req("point", "point: P")) {
            if (auto s = Name(*v, "point", d.name, "a point or vector name")) d.point = *s;
          }
          if (const YAML::Node* v = req("axis", "axis: x")) {
            if (auto a = Axis(*v, d.name)) d.axis = *a;
          }
          law("law", d.law);
          break;
        case DKind::kDistance:
          if (const YAML::Node* v = req("points", "points: [A, B]")) {
            if (auto s = Names(*v, "points", d.name, 2, "point names")) d.points = *s;
          }
          law("law", d.law);
          break;
        case DKind::kAngle:
          operand("a", d.a);
          operand("b", d.b);
          if (const YAML::Node* v = e.Find("axis")) {
            if (auto s = Name(*v, "axis", d.name, "a fixed vector name")) d.rotation_axis = *s;
          }
          law("law", d.law);
          break;
        case DKind::kOrientation:
          if (const YAML::Node* v = req("vectors", "vectors: [u, v, w]")) {
            if (auto s = Names(*v, "vectors", d.name, 3, "vector names")) d.vectors = *s;
          }
          law("roll", d.roll);
          law("pitch", d.pitch);
          law("yaw", d.yaw);
          break;
      }
      model_.drivers.push_back(std::move(d));
    }
  }

  // A group of a mechanism owns unknowns and equations; a group of a synthetic model (the file
  // has a scenario) owns neither and may give its matrices' size and sparsity. Both kinds of
  // key are read in either kind of model, so that the check can say which belongs where.
  void ReadGroups(const YAML::Node& n) {
    const std::string example = synthetic_ ? "{name: SG1, size: 15, sparsity: 70}"
                                           : "{name: g1, unknowns: [B], equations: [c1, d1]}";
    // `groups: auto` asks for the automatic decomposition, as no groups do; it is recorded so
    // that saving the model keeps what the user wrote.
    if (n.IsScalar() && n.Scalar() == "auto") {
      model_.auto_groups = true;
      model_.auto_groups_where = Where(n);
      return;
    }
    if (n.IsScalar()) {
      Error(n, "", "'groups' must be a list of groups or 'auto', not " + Describe(n),
            "write 'groups: auto' (or leave groups out) for the automatic decomposition, or "
            "list the groups: '  - " +
                example + "'");
      return;
    }
    for (const YAML::Node& item : Items(n, "groups", example)) {
      Group g;
      g.where = Where(item);
      g.name = ElementName(item, "group", example);
      Entries e =
          Map(item, {"name", "unknowns", "equations", "size", "sparsity"}, "a group", g.name);
      auto list = [&](const std::string& key, const std::string& ex) {
        return synthetic_ ? e.Find(key) : Require(e, item, key, "a group", g.name, ex);
      };
      if (const YAML::Node* v = list("unknowns", "unknowns: [B]")) {
        g.unknowns_where = Where(*v);
        if (auto s = Names(*v, "unknowns", g.name, -1, "point and vector names")) g.unknowns = *s;
      }
      if (const YAML::Node* v = list("equations", "equations: [c1, d1]")) {
        g.equations_where = Where(*v);
        if (auto s = Names(*v, "equations", g.name, -1, "constraint and driver names")) {
          g.equations = *s;
        }
      }
      // 0 (size) and -1 (sparsity) stand for "the scenario's" in the model, so a file may not
      // write them; the other ranges are the check's.
      if (const YAML::Node* v = e.Find("size")) {
        if (auto x = Integer(*v, "size", g.name, "15")) {
          if (*x < 1) {
            Error(*v, g.name, "'size' must be at least 1, not " + std::to_string(*x),
                  "give the dimension of the group's matrices (1..20000), or leave size out for "
                  "the scenario's dimT (a group without predecessors) or dimSG");
          } else {
            g.size = *x;
          }
        }
      }
      if (const YAML::Node* v = e.Find("sparsity")) {
        if (auto x = Integer(*v, "sparsity", g.name, "70")) {
          if (*x < 0) {
            Error(*v, g.name, "'sparsity' must be 0 or more, not " + std::to_string(*x),
                  "give the percentage of zeros (0..99), or leave sparsity out for the "
                  "scenario's");
          } else {
            g.sparsity = *x;
          }
        }
      }
      model_.groups.push_back(std::move(g));
    }
  }

  void ReadConnections(const YAML::Node& n) {
    const std::string example = "{from: g1, to: g2}";
    for (const YAML::Node& item : Items(n, "connections", example)) {
      Connection c;
      c.where = Where(item);
      Entries e = Map(item, {"from", "to"}, "a connection", "");
      if (const YAML::Node* v = Require(e, item, "from", "a connection", "", "from: GROUP")) {
        if (auto s = Name(*v, "from", "", "a group name")) c.from = *s;
      }
      if (const YAML::Node* v = Require(e, item, "to", "a connection", "", "to: GROUP")) {
        if (auto s = Name(*v, "to", "", "a group name")) c.to = *s;
      }
      model_.connections.push_back(std::move(c));
    }
  }

  void ReadOutputs(const YAML::Node& n) {
    const std::string example = "{name: Cx, kind: coordinate, point: C, axis: x}";
    for (const YAML::Node& item : Items(n, "outputs", example)) {
      Output o;
      o.where = Where(item);
      o.name = ElementName(item, "output", example);
      const KindSpec<OKind>* spec = Kind(item, OutputKinds(), "output", o.name);
      if (spec == nullptr) {
        model_.outputs.push_back(std::move(o));
        continue;
      }
      o.kind = spec->kind;
      const std::string what = std::string("a ") + spec->name + " output";
      Entries e = Map(item, KeysOf(*spec), what, o.name);
      auto req = [&](const std::string& key, const std::string& ex) {
        return Require(e, item, key, what, o.name, ex);
      };
      switch (o.kind) {
        case OKind::kDistance:
          if (const YAML::Node* v = req("points", "points: [A, B]")) {
            if (auto s = Names(*v, "points", o.name, 2, "point names")) o.points = *s;
          }
          break;
        case OKind::kCoordinate:
          if (const YAML::Node* v = req("point", "point: P")) {
            if (auto s = Name(*v, "point", o.name, "a point or vector name")) o.point = *s;
          }
          if (const YAML::Node* v = req("axis", "axis: x")) {
            if (auto a = Axis(*v, o.name)) o.axis = *a;
          }
          break;
        case OKind::kAngle:
          for (const char* key : {"a", "b"}) {
            if (const YAML::Node* v = req(key, std::string(key) + ": u")) {
              if (auto op = ReadOperand(*v, key, o.name)) (key[0] == 'a' ? o.a : o.b) = *op;
            }
          }
          break;
      }
      model_.outputs.push_back(std::move(o));
    }
  }

  void ReadSettings(const YAML::Node& n) {
    Settings& s = model_.settings;
    s.where = Where(n);
    if (n.IsNull()) return;
    if (!n.IsMap()) {
      Error(n, "settings", "'settings' must be a map, not " + Describe(n),
            "write settings: {tEnd: 1, tIncr: 0.001}");
      return;
    }
    const std::vector<std::pair<std::string, Scalar*>> numbers = {
        {"tEnd", &s.t_end},
        {"tIncr", &s.t_incr},
        {"absoluteTolerance", &s.absolute_tolerance},
        {"relativeTolerance", &s.relative_tolerance},
        {"residualTolerance", &s.residual_tolerance},
    };
    std::vector<std::string> keys;
    for (const auto& [k, p] : numbers) keys.push_back(k);
    keys.insert(keys.end(), {"maxIterations", "onFailure", "trajectory"});
    Entries e = Map(n, keys, "settings", "settings");
    for (const auto& [k, p] : numbers) {
      if (const YAML::Node* v = e.Find(k)) {
        if (auto x = Number(*v, k, "settings")) *p = *x;
      }
    }
    if (const YAML::Node* v = e.Find("maxIterations")) {
      if (auto x = Integer(*v, "maxIterations", "settings")) s.max_iterations = *x;
    }
    auto choice = [&](const std::string& key, const std::string& yes, const std::string& no,
                      bool& out) {
      const YAML::Node* v = e.Find(key);
      if (v == nullptr) return;
      if (v->IsScalar() && (v->Scalar() == yes || v->Scalar() == no)) {
        out = v->Scalar() == yes;
        return;
      }
      Error(*v, "settings", "'" + key + "' must be " + yes + " or " + no + ", not " + Describe(*v),
            "write " + key + ": " + yes + " or " + key + ": " + no);
    };
    choice("onFailure", "stop", "continue", s.stop_on_failure);
    choice("trajectory", "coordinates", "outputs", s.write_coordinates);
  }

  // --- scenario, scripts, config ------------------------------------------------------------

  // The map of a section, or nullopt (with a diagnostic unless it is empty: `scripts:` alone
  // means every default).
  std::optional<Entries> SectionMap(const YAML::Node& n, const std::string& section,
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

  // The value of `key`, with its location recorded under `key`.
  const YAML::Node* Key(const Entries& e, const std::string& key, KeyLocations& where) {
    const YAML::Node* v = e.Find(key);
    if (v != nullptr) where[key] = Where(*v);
    return v;
  }

  void IntegerKey(const Entries& e, const std::string& section, const std::string& key,
                  const std::string& example, KeyLocations& where, int& out) {
    if (const YAML::Node* v = Key(e, key, where)) {
      if (auto x = Integer(*v, key, section, example)) out = *x;
    }
  }

  void TextKey(const Entries& e, const std::string& section, const std::string& key,
               const std::string& expected, KeyLocations& where, std::string& out) {
    if (const YAML::Node* v = Key(e, key, where)) {
      if (auto x = Text(*v, key, section, expected)) out = *x;
    }
  }

  // The entries of the list under `key`, each with its location recorded as "key[i]"; empty
  // (with a diagnostic) when the value is not a list.
  std::vector<YAML::Node> ListKey(const Entries& e, const std::string& section,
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

  // A list of scalars; any text, even empty (the check says which texts mean something).
  std::optional<std::vector<std::string>> TextList(const Entries& e, const std::string& section,
                                                   const std::string& key,
                                                   const std::string& expected,
                                                   const std::string& example,
                                                   KeyLocations& where) {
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

  void ReadScenario(const YAML::Node& n) {
    Scenario& sc = model_.scenario.emplace();
    sc.where = Where(n);
    const std::string example = "{numSG: 6, dimT: 12, dimSG: 15, sparsity: 70, nIntIter: 1}";
    std::optional<Entries> e = SectionMap(
        n, "scenario",
        {"numSG", "dimT", "dimSG", "sparsity", "nIntIter", "pattern", "routines", "seed"}, example);
    if (!e) return;
    KeyLocations& at = sc.key_where;
    IntegerKey(*e, "scenario", "numSG", "6", at, sc.num_sg);
    IntegerKey(*e, "scenario", "dimT", "12", at, sc.dim_t);
    IntegerKey(*e, "scenario", "dimSG", "15", at, sc.dim_sg);
    IntegerKey(*e, "scenario", "sparsity", "70", at, sc.sparsity);
    IntegerKey(*e, "scenario", "nIntIter", "1", at, sc.n_int_iter);
    if (const YAML::Node* v = Key(*e, "pattern", at)) {
      using P = Scenario::Pattern;
      static const std::vector<std::pair<std::string, P>> patterns = {
          {"random", P::kRandom}, {"banded", P::kBanded}, {"block", P::kBlock}};
      bool found = false;
      for (const auto& [name, pattern] : patterns) {
        if (v->IsScalar() && v->Scalar() == name) {
          sc.pattern = pattern;
          found = true;
        }
      }
      if (!found) {
        Error(*v, "scenario", "'pattern' must be random, banded or block, not " + Describe(*v),
              "write pattern: random (zeros anywhere, as the paper), banded (the nearest "
              "diagonals) or block (diagonal blocks, as a multibody Jacobian)");
      }
    }
    if (auto r =
            TextList(*e, "scenario", "routines", "a routine name", "[solve, multiply, add]", at)) {
      sc.routines = *r;
    }
    if (const YAML::Node* v = Key(*e, "seed", at)) {
      unsigned long long seed = 0;
      const std::string text = v->IsScalar() ? v->Scalar() : std::string();
      auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), seed);
      if (!text.empty() && ec == std::errc() && end == text.data() + text.size() &&
          seed <= std::numeric_limits<unsigned>::max()) {
        sc.seed = static_cast<unsigned>(seed);
      } else {
        Error(*v, "scenario",
              "'seed' must be a whole number from 0 to " +
                  std::to_string(std::numeric_limits<unsigned>::max()) + ", not " + Describe(*v),
              "write seed: 1 (the same seed gives the same matrices)");
      }
    }
  }

  // "ExI": E explicit threads, I implicit threads, both written in decimal digits.
  static std::optional<std::pair<int, int>> ThreadPair(const std::string& text) {
    const size_t x = text.find('x');
    if (x == std::string::npos || x == 0 || x + 1 == text.size()) return std::nullopt;
    auto digits = [&](size_t from, size_t to) -> std::optional<int> {
      int v = 0;
      for (size_t i = from; i < to; ++i) {
        if (!std::isdigit(static_cast<unsigned char>(text[i]))) return std::nullopt;
      }
      auto [end, ec] = std::from_chars(text.data() + from, text.data() + to, v);
      if (ec != std::errc() || end != text.data() + to) return std::nullopt;
      return v;
    };
    std::optional<int> e = digits(0, x);
    std::optional<int> i = digits(x + 1, text.size());
    if (!e || !i) return std::nullopt;
    return std::pair{*e, *i};
  }

  void ReadScripts(const YAML::Node& n) {
    Scripts& sc = model_.scripts;
    model_.has_scripts = true;
    sc.where = Where(n);
    std::optional<Entries> e = SectionMap(
        n, "scripts", {"maxThreads", "threads", "gpus", "backends"},
        "{maxThreads: 0, threads: [\"1x1\", \"2x1\"], gpus: [0], backends: [dense-small]}");
    if (!e) return;
    KeyLocations& at = sc.key_where;
    IntegerKey(*e, "scripts", "maxThreads", "0", at, sc.max_threads);
    if (e->Find("threads") != nullptr) {
      sc.threads.clear();
      const std::string hint =
          "write each pair as \"ExI\", E explicit and I implicit threads: threads: [\"1x1\", "
          "\"2x1\", \"1x2\"]";
      for (const YAML::Node& item :
           ListKey(*e, "scripts", "threads", "[\"1x1\", \"2x1\", \"1x2\"]", at)) {
        std::optional<std::pair<int, int>> pair;
        if (item.IsScalar()) pair = ThreadPair(item.Scalar());
        if (pair) {
          sc.threads.push_back(*pair);
          continue;
        }
        if (item.IsSequence() && item.size() == 2 && item[0].IsScalar() && item[1].IsScalar()) {
          const std::string e0 = item[0].Scalar(), i0 = item[1].Scalar();
          Error(item, "scripts",
                "an entry of 'threads' must be the text \"ExI\", not the list [" + e0 + ", " + i0 +
                    "]",
                "write \"" + e0 + "x" + i0 + "\" instead");
          continue;
        }
        Error(item, "scripts",
              "an entry of 'threads' must be \"ExI\" (such as \"2x1\"), not " + Describe(item),
              hint);
      }
    }
    if (e->Find("gpus") != nullptr) {
      sc.gpus.clear();
      for (const YAML::Node& item : ListKey(*e, "scripts", "gpus", "[0, 1]", at)) {
        int x = 0;
        const std::string text = item.IsScalar() ? item.Scalar() : std::string();
        auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
        if (!text.empty() && ec == std::errc() && end == text.data() + text.size()) {
          sc.gpus.push_back(x);
        } else {
          Error(item, "scripts", "an entry of 'gpus' must be a whole number, not " + Describe(item),
                "write gpus: [0, 1] (the GPU counts to try)");
        }
      }
    }
    if (auto b = TextList(*e, "scripts", "backends", "a backend choice",
                          "[dense-small, \"terminal=dense-blis,structural=dense-small\"]", at)) {
      sc.backends = *b;
    }
  }

  void ReadConfig(const YAML::Node& n) {
    RunConfig& c = model_.config;
    model_.has_config = true;
    c.where = Where(n);
    std::optional<Entries> e =
        SectionMap(n, "config",
                   {"mode", "repetitions", "database", "explicitThreads", "implicitThreads",
                    "backend", "gpus", "gpuInterface"},
                   "{mode: simple, explicitThreads: 2, implicitThreads: 1, backend: dense-small}");
    if (!e) return;
    KeyLocations& at = c.key_where;
    TextKey(*e, "config", "mode", "simple, normal, training or autotuning", at, c.mode);
    IntegerKey(*e, "config", "repetitions", "3", at, c.repetitions);
    TextKey(*e, "config", "database", "a file name", at, c.database);
    IntegerKey(*e, "config", "explicitThreads", "2", at, c.explicit_threads);
    IntegerKey(*e, "config", "implicitThreads", "1", at, c.implicit_threads);
    TextKey(*e, "config", "backend", "a backend choice", at, c.backend);
    IntegerKey(*e, "config", "gpus", "0", at, c.gpus);
    TextKey(*e, "config", "gpuInterface", "device or host-solve", at, c.gpu_interface);
  }

  ParameterOverrides overrides_;
  bool synthetic_ = false;  // the file has a scenario: its groups own no unknowns or equations
  std::set<std::string> used_overrides_;
  std::set<std::string> declared_;
  std::map<std::string, double> values_;
  Model model_;
  Diagnostics diagnostics_;
};

}  // namespace

ReadResult ReadModelText(const std::string& text, const std::string& /*file*/,
                         const ParameterOverrides& overrides) {
  return Reader(overrides).Read(text);
}

ReadResult ReadElementText(const Model& context, const std::string& section,
                           const std::string& text) {
  return Reader({}).ReadElement(context, section, text);
}

std::string ReadModelFileText(const std::string& path) {
  // O_NONBLOCK: opening a FIFO must not wait for a writer; it is refused below unread.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw InputError(path + ": cannot open: " + std::strerror(errno) + "; check the path");
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    throw InputError(path + ": cannot read: " + std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) {
    throw InputError(path + ": is a folder, not a model file; name a .yaml file");
  }
  if (!S_ISREG(st.st_mode)) {
    throw InputError(path +
                     ": is not a regular file (a FIFO, a device or a socket), so it could block "
                     "or never end; gesim reads model files from regular files only: save it "
                     "to a file first");
  }
  std::string text;
  char buffer[1 << 16];
  // One byte past the limit is enough to know that the file is over it.
  while (text.size() <= kMaxModelFileBytes) {
    const std::size_t want = std::min(sizeof buffer, kMaxModelFileBytes + 1 - text.size());
    const ssize_t got = ::read(fd, buffer, want);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError(path + ": cannot read: " + std::strerror(errno));
    if (got == 0) break;
    text.append(buffer, static_cast<std::size_t>(got));
  }
  return text;
}

ReadResult ReadModelFile(const std::string& path, const ParameterOverrides& overrides) {
  std::string text;
  try {
    text = ReadModelFileText(path);
  } catch (const InputError& e) {
    ReadResult result;
    Diagnostic d;
    d.message = e.what();
    d.hint = "check the path and the file's permissions";
    result.diagnostics.push_back(d);
    return result;
  }
  return ReadModelText(text, path, overrides);
}

Model LoadModel(const std::string& path, const ParameterOverrides& overrides) {
  const std::string text = ReadModelFileText(path);  // InputError when unreadable
  ReadResult result = ReadModelText(text, path, overrides);
  for (const Diagnostic& d : result.diagnostics) {
    if (d.severity != Diagnostic::Severity::kError) continue;
    std::string message = d.element.empty() ? "" : "'" + d.element + "': ";
    message += d.message;
    if (!d.hint.empty()) message += "; " + d.hint;
    throw ModelError(path, d.line, d.element, message);
  }
  return std::move(result.model);
}

}  // namespace gesim::model
