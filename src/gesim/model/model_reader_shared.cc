// The sections every kind of model has: parameters, groups and their connections, settings,
// and the run sections scripts and config.
#include <cctype>
#include <charconv>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gesim/model/expression.h"
#include "gesim/model/model_reader_internal.h"

namespace gesim::model::internal {

void Reader::ReadParameters(const YAML::Node& n) {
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

void Reader::ReadGroups(const YAML::Node& n) {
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
    Entries e = Map(item, {"name", "unknowns", "equations", "size", "sparsity"}, "a group", g.name);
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

void Reader::ReadConnections(const YAML::Node& n) {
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

void Reader::ReadSettings(const YAML::Node& n) {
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
  keys.insert(keys.end(), {"maxIterations", "onFailure", "trajectory", "trajectoryEvery",
                           "trajectoryLevels", "trajectoryFormat"});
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
  if (const YAML::Node* v = e.Find("trajectoryEvery")) {
    if (auto x = Integer(*v, "trajectoryEvery", "settings")) {
      if (*x >= 1) {
        s.trajectory_every = *x;
      } else {
        Error(*v, "settings", "'trajectoryEvery' must be at least 1, not " + std::to_string(*x),
              "write trajectoryEvery: 10 to keep every 10th step (1 keeps every step)");
      }
    }
  }
  if (const YAML::Node* v = e.Find("trajectoryLevels")) {
    // A list [q, v] or the text "q,v".
    std::string text;
    bool words = v->IsScalar();
    if (v->IsScalar()) text = v->Scalar();
    if (v->IsSequence()) {
      words = true;
      for (const YAML::Node& item : *v) {
        if (!item.IsScalar()) words = false;
        if (words) text += (text.empty() ? "" : ",") + item.Scalar();
      }
    }
    const auto levels = words ? ParseTrajectoryLevels(text) : std::nullopt;
    if (levels) {
      s.trajectory_levels = *levels;
    } else {
      Error(*v, "settings",
            "'trajectoryLevels' must list some of q, v, a once each, not " + Describe(*v),
            "write trajectoryLevels: [q, v, a] (positions, velocities, accelerations)");
    }
  }
  if (const YAML::Node* v = e.Find("trajectoryFormat")) {
    if (v->IsScalar() && (v->Scalar() == "csv" || v->Scalar() == "hdf5")) {
      s.trajectory_format = v->Scalar();
    } else {
      Error(*v, "settings", "'trajectoryFormat' must be csv or hdf5, not " + Describe(*v),
            "write trajectoryFormat: csv or trajectoryFormat: hdf5");
    }
  }
}

std::optional<std::pair<int, int>> Reader::ThreadPair(const std::string& text) {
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

void Reader::ReadScripts(const YAML::Node& n) {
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
        Error(
            item, "scripts",
            "an entry of 'threads' must be the text \"ExI\", not the list [" + e0 + ", " + i0 + "]",
            "write \"" + e0 + "x" + i0 + "\" instead");
        continue;
      }
      Error(item, "scripts",
            "an entry of 'threads' must be \"ExI\" (such as \"2x1\"), not " + Describe(item), hint);
    }
  }
  if (e->Find("gpus") != nullptr) {
    sc.gpus.clear();
    for (const YAML::Node& item : ListKey(*e, "scripts", "gpus", "[0, 1]", at)) {
      if (std::optional<int> x = WholeNumber<int>(item)) {
        sc.gpus.push_back(*x);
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

void Reader::ReadConfig(const YAML::Node& n) {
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

}  // namespace gesim::model::internal
