// The reader of model files shared by the files that implement it: model_reader.cc (the entry
// points, the format's limits, the top-level sections), model_reader_values.cc (YAML values
// with their diagnostics), model_reader_mechanism.cc (points, vectors, constraints, drivers,
// outputs), model_reader_scenario.cc (a synthetic model's scenario) and model_reader_shared.cc
// (parameters, groups, connections, settings, scripts, config). Not installed: it names
// yaml-cpp's types, which stay private to the module.
#ifndef GESIM_MODEL_MODEL_READER_INTERNAL_H_
#define GESIM_MODEL_MODEL_READER_INTERNAL_H_

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "gesim/core/diagnostic.h"
#include "gesim/model/model.h"
#include "gesim/model/model_reader.h"

namespace gesim::model::internal {

// The line and column of a node (1-based), or none for a node made in code.
Location Where(const YAML::Node& node);

// How a node is named in messages: "a list", "a map", "'text'" or "empty".
std::string Describe(const YAML::Node& node);

// A number written plainly (YAML int or float, .inf, .nan); nullopt for anything else, which is
// then read as an expression.
std::optional<double> PlainNumber(std::string s);

// A scalar that is a whole number of type T written in full ("12"; not "12.0", "+12", " 12" or
// one out of T's range), or nullopt.
template <typename T>
std::optional<T> WholeNumber(const YAML::Node& n) {
  if (!n.IsScalar()) return std::nullopt;
  const std::string& s = n.Scalar();
  T v{};
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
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

// Reads one document into a Model, collecting every problem as a diagnostic with its line.
class Reader {
 public:
  explicit Reader(const ParameterOverrides& overrides) : overrides_(overrides) {}

  ReadResult Read(const std::string& text);

  // One item of an element section, read by that section's member as if it were the only item
  // of the section in a file with `context`'s dimension, kind and parameters.
  ReadResult ReadElement(const Model& context, const std::string& section, const std::string& text);

 private:
  // --- the document and its top-level sections (model_reader.cc) ---------------------------

  // A top-level section: its key and the member that reads its value. Sections are read in the
  // order of this table, whatever their order in the file, so that `dimension` and `parameters`
  // are known before the elements that use them. A new section is one more row and one member.
  struct Section {
    const char* key;
    void (Reader::*read)(const YAML::Node& value);
  };
  static const std::vector<Section>& Sections();
  static bool ElementSection(const std::string& key);

  // The YAML document of `text`, or nullopt with the diagnostic (over the limits, malformed).
  std::optional<YAML::Node> Parse(const std::string& text);
  ReadResult Finish();
  void ReadRoot(const YAML::Node& root);
  void ReadVersion(const YAML::Node& n);
  void ReadName(const YAML::Node& n);
  void ReadDescription(const YAML::Node& n);
  void ReadDimension(const YAML::Node& n);
  // The coordinate count arrays must have; -1 (any) when the dimension itself is wrong, which
  // the coherence check reports once instead of at every point.
  int Dimension() const;

  // --- values, each checked with its diagnostic (model_reader_values.cc) --------------------

  void Error(const YAML::Node& at, const std::string& element, const std::string& message,
             const std::string& hint);
  // Checks the keys of a map against `allowed` (unknown and repeated keys are diagnostics) and
  // returns its entries. `what` names the map in messages ("distance constraint").
  Entries Map(const YAML::Node& map, const std::vector<std::string>& allowed,
              const std::string& what, const std::string& element);
  // The value of a required key; a diagnostic at the map when it is absent.
  const YAML::Node* Require(const Entries& e, const YAML::Node& map, const std::string& key,
                            const std::string& what, const std::string& element,
                            const std::string& example);
  std::optional<std::string> Text(const YAML::Node& n, const std::string& key,
                                  const std::string& element, const std::string& expected);
  std::optional<std::string> Name(const YAML::Node& n, const std::string& key,
                                  const std::string& element, const std::string& expected);
  std::optional<double> ParameterValue(const std::string& name) const;
  std::optional<Scalar> Number(const YAML::Node& n, const std::string& key,
                               const std::string& element);
  // `example`, when given, is the value the hint suggests ("write dimT: 12").
  std::optional<int> Integer(const YAML::Node& n, const std::string& key,
                             const std::string& element, const std::string& example = "");
  std::optional<int> Axis(const YAML::Node& n, const std::string& element);
  // A list of names; `count` < 0 takes any length.
  std::optional<std::vector<std::string>> Names(const YAML::Node& n, const std::string& key,
                                                const std::string& element, int count,
                                                const std::string& what);
  std::optional<std::vector<Scalar>> Numbers(const YAML::Node& n, const std::string& key,
                                             const std::string& element, int count);
  // The items of a section that must be a list of maps; `example` shows one item.
  std::vector<YAML::Node> Items(const YAML::Node& n, const std::string& section,
                                const std::string& example);
  // The element's name; a diagnostic when it is missing.
  std::string ElementName(const YAML::Node& map, const std::string& what,
                          const std::string& example);
  // The map of a section, or nullopt (with a diagnostic unless it is empty: `scripts:` alone
  // means every default).
  std::optional<Entries> SectionMap(const YAML::Node& n, const std::string& section,
                                    const std::vector<std::string>& keys,
                                    const std::string& example);
  // The value of `key`, with its location recorded under `key`.
  const YAML::Node* Key(const Entries& e, const std::string& key, KeyLocations& where);
  void IntegerKey(const Entries& e, const std::string& section, const std::string& key,
                  const std::string& example, KeyLocations& where, int& out);
  void TextKey(const Entries& e, const std::string& section, const std::string& key,
               const std::string& expected, KeyLocations& where, std::string& out);
  // The entries of the list under `key`, each with its location recorded as "key[i]"; empty
  // (with a diagnostic) when the value is not a list.
  std::vector<YAML::Node> ListKey(const Entries& e, const std::string& section,
                                  const std::string& key, const std::string& example,
                                  KeyLocations& where);
  // A list of scalars; any text, even empty (the check says which texts mean something).
  std::optional<std::vector<std::string>> TextList(const Entries& e, const std::string& section,
                                                   const std::string& key,
                                                   const std::string& expected,
                                                   const std::string& example, KeyLocations& where);

  // --- the mechanism (model_reader_mechanism.cc) --------------------------------------------

  // Kind lookup shared by constraints, drivers and outputs.
  template <typename K>
  const KindSpec<K>* Kind(const YAML::Node& map, const std::vector<KindSpec<K>>& kinds,
                          const std::string& what, const std::string& element);
  template <typename K>
  static std::vector<std::string> KeysOf(const KindSpec<K>& spec);
  // A vector name, or [from, to] for the point difference to - from.
  std::optional<Operand> ReadOperand(const YAML::Node& n, const std::string& key,
                                     const std::string& element);
  std::optional<MotionLaw> Law(const YAML::Node& n, const std::string& key,
                               const std::string& element);
  void ReadPointList(const YAML::Node& n, const std::string& section, const std::string& what,
                     std::vector<Point>& out);
  void ReadPoints(const YAML::Node& n);
  void ReadVectors(const YAML::Node& n);
  void ReadConstraints(const YAML::Node& n);
  template <typename F>
  void ReadDot(const YAML::Node& item, const Entries& e, Constraint& c, F&& operand);
  void ReadLinear(const YAML::Node& item, const Entries& e, Constraint& c);
  void ReadDrivers(const YAML::Node& n);
  void ReadOutputs(const YAML::Node& n);

  // --- a synthetic model's scenario (model_reader_scenario.cc) ------------------------------

  void ReadScenario(const YAML::Node& n);

  // --- the sections of both kinds of model (model_reader_shared.cc) -------------------------

  void ReadParameters(const YAML::Node& n);
  // A group of a mechanism owns unknowns and equations; a group of a synthetic model (the file
  // has a scenario) owns neither and may give its matrices' size and sparsity. Both kinds of
  // key are read in either kind of model, so that the check can say which belongs where.
  void ReadGroups(const YAML::Node& n);
  void ReadConnections(const YAML::Node& n);
  void ReadSettings(const YAML::Node& n);
  // "ExI": E explicit threads, I implicit threads, both written in decimal digits.
  static std::optional<std::pair<int, int>> ThreadPair(const std::string& text);
  void ReadScripts(const YAML::Node& n);
  void ReadConfig(const YAML::Node& n);

  ParameterOverrides overrides_;
  bool synthetic_ = false;  // the file has a scenario: its groups own no unknowns or equations
  std::set<std::string> used_overrides_;
  std::set<std::string> declared_;
  std::map<std::string, double> values_;
  Model model_;
  Diagnostics diagnostics_;
};

}  // namespace gesim::model::internal

#endif  // GESIM_MODEL_MODEL_READER_INTERNAL_H_
