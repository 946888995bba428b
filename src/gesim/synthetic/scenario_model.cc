// The model `gesim new scenario` writes (MakeScenarioModel in synthetic_system.h). The choice of
// its defaults (steps, repetitions, scripts) is explained in docs/synthetic.md.
#include <cstdio>
#include <string>

#include "gesim/core/number_text.h"
#include "gesim/linalg/backend_registry.h"
#include "gesim/synthetic/synthetic_system.h"

namespace gesim::synthetic {

namespace {

std::string Number(double v) { return NumberText(v); }

// The command line that makes this model again.
std::string CommandLine(const ScenarioParameters& p) {
  const model::Scenario& s = p.scenario;
  std::string line = "gesim new scenario --numSG " + std::to_string(s.num_sg) + " --dimT " +
                     std::to_string(s.dim_t) + " --dimSG " + std::to_string(s.dim_sg) +
                     " --sparsity " + std::to_string(s.sparsity) + " --nIntIter " +
                     std::to_string(s.n_int_iter) + " --pattern " + ToString(s.pattern) +
                     " --tEnd " + Number(p.t_end) + " --tIncr " + Number(p.t_incr) + " --seed " +
                     std::to_string(s.seed);
  const model::Scenario defaults;
  if (s.routines != defaults.routines) {
    std::string list;
    for (const std::string& r : s.routines) list += (list.empty() ? "" : ",") + r;
    line += " --routines " + list;
  }
  if (p.name != ScenarioParameters{}.name) line += " --name " + p.name;
  return line;
}

}  // namespace

model::Model MakeScenarioModel(const ScenarioParameters& parameters) {
  const model::Scenario& s = parameters.scenario;
  model::Model m;
  m.name = parameters.name;
  m.description = "The source paper's synthetic scenario: a terminal group T (dimT " +
                  std::to_string(s.dim_t) + ") then " + std::to_string(s.num_sg) +
                  " structural groups SG1..SG" + std::to_string(s.num_sg) + " (dimSG " +
                  std::to_string(s.dim_sg) + ") after it, " + std::to_string(s.sparsity) +
                  "% zeros, " + ToString(s.pattern) +
                  " patterns; write groups and connections for any other DAG. Made by: " +
                  CommandLine(parameters);
  m.scenario = s;
  m.settings.t_end = parameters.t_end;
  m.settings.t_incr = parameters.t_incr;

  // The sweep of the normal and training modes: one explicit and one implicit thread, two
  // explicit threads, two implicit threads; the three CPU backends that cover the small dense
  // (dense-small), large dense (dense-lapack) and sparse (sparse-klu) cases, where built.
  m.scripts.threads = {{1, 1}, {2, 1}, {1, 2}};
  m.scripts.gpus = {0};
  const linalg::BackendRegistry& registry = linalg::BackendRegistry::Instance();
  for (const char* name : {"dense-small", "dense-lapack", "sparse-klu"}) {
    if (registry.Find(name) != nullptr) m.scripts.backends.push_back(name);
  }
  m.has_scripts = true;
  m.config.mode = "simple";
  m.config.repetitions = 2;
  m.config.explicit_threads = 1;
  m.config.implicit_threads = 1;
  m.config.backend = "dense-small";
  m.config.gpus = 0;
  m.has_config = true;
  SyntheticSystem::Compile(m);  // a parameter out of range: ModelError naming it
  return m;
}

}  // namespace gesim::synthetic
