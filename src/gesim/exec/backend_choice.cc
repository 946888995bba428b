#include "gesim/exec/backend_choice.h"

#include <algorithm>
#include <memory>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/exec/backend_choice_text.h"
#include "gesim/exec/mechanism_workload.h"
#include "gesim/linalg/auto_solver.h"
#include "gesim/linalg/backend_registry.h"

namespace gesim::exec {

namespace {

std::string Syntax() { return std::string("; ") + kBackendChoiceSyntax; }

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

// A backend choice the caller passed cannot be used: the message names the choice, never the
// option it came from (the CLI shows it as "--backend: ...", by the reason).
[[noreturn]] void Refuse(const std::string& detail) {
  throw ArgumentError(kBackendChoicePrefix + detail, "backend-choice");
}

// The registry's name for `name`, or an ArgumentError listing the registered backends.
std::string CheckBackend(const std::string& name) {
  try {
    return linalg::BackendRegistry::Instance().Get(name).name;
  } catch (const linalg::UnknownBackendError& e) {
    Refuse(e.what());
  }
}

}  // namespace

BackendChoice BackendChoice::Parse(const std::vector<std::string>& texts) {
  BackendChoice choice;
  bool all_given = false;
  std::vector<std::string> keys;  // to refuse a key given twice
  for (const auto& text : texts) {
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = text.find(',', start);
      const std::string entry =
          Trim(text.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (entry.empty()) {
        Refuse("empty entry in '" + text + "'" + Syntax());
      }
      const std::size_t eq = entry.find('=');
      if (eq == std::string::npos) {
        if (all_given) {
          Refuse("a backend for every group is given twice ('" + text + "')" + Syntax());
        }
        choice.all_ = CheckBackend(entry);
        all_given = true;
      } else {
        const std::string key = Trim(entry.substr(0, eq));
        const std::string name = Trim(entry.substr(eq + 1));
        if (key.empty() || name.empty()) {
          Refuse("'" + entry + "' needs a key and a backend" + Syntax());
        }
        for (const auto& k : keys) {
          if (k == key) Refuse("'" + key + "' is given twice" + Syntax());
        }
        keys.push_back(key);
        const std::string backend = CheckBackend(name);
        if (key == "terminal") {
          choice.terminal_ = backend;
        } else if (key == "structural") {
          choice.structural_ = backend;
        } else {
          choice.by_group_.emplace_back(key, backend);
        }
      }
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  return choice;
}

void BackendChoice::Validate(const std::vector<GroupNode>& groups) const {
  for (const auto& [group, backend] : by_group_) {
    bool found = false;
    for (const auto& g : groups) found = found || g.name == group;
    if (found) continue;
    std::string names;
    for (const auto& g : groups) names += (names.empty() ? "" : ", ") + g.name;
    Refuse("the model has no group '" + group + "' (its groups: " + names +
           "; or use the classes terminal and structural)");
  }
}

const std::string& BackendChoice::BackendFor(const std::string& group, bool terminal) const {
  for (const auto& [name, backend] : by_group_) {
    if (name == group) return backend;
  }
  const std::string& by_class = terminal ? terminal_ : structural_;
  return by_class.empty() ? all_ : by_class;
}

std::vector<std::string> BackendChoice::Assign(const std::vector<GroupNode>& groups) const {
  std::vector<std::string> out;
  out.reserve(groups.size());
  for (const auto& g : groups) out.push_back(BackendFor(g));
  return out;
}

std::string BackendChoice::ToString() const {
  std::string out = all_;
  if (!terminal_.empty()) out += ",terminal=" + terminal_;
  if (!structural_.empty()) out += ",structural=" + structural_;
  for (const auto& [group, backend] : by_group_) out += "," + group + "=" + backend;
  return out;
}

void BackendChoice::Validate(const kinematics::System& system) const {
  Validate(GroupNodes(system));
}

std::vector<std::string> BackendChoice::Assign(const kinematics::System& system) const {
  return Assign(GroupNodes(system));
}

std::string AutoChoiceText(const std::vector<std::string>& asked,
                           const std::vector<std::string>& chosen) {
  std::vector<std::pair<std::string, int>> counts;
  for (std::size_t g = 0; g < asked.size() && g < chosen.size(); ++g) {
    if (asked[g] != linalg::kAutoBackend) continue;
    auto it = std::find_if(counts.begin(), counts.end(),
                           [&](const auto& c) { return c.first == chosen[g]; });
    if (it == counts.end()) {
      counts.emplace_back(chosen[g], 1);
    } else {
      ++it->second;
    }
  }
  std::string out;
  for (const auto& [name, count] : counts) {
    out += (out.empty() ? "auto: " : ", ") + std::to_string(count) + " " + name;
  }
  return out;
}

kinematics::SolverFactory BackendChoice::Factory() const {
  return [choice = *this](const kinematics::GroupInfo& group, const linalg::SparsityPattern&) {
    return linalg::BackendRegistry::Instance().Create(
        choice.BackendFor(group.name, group.terminal));
  };
}

}  // namespace gesim::exec
