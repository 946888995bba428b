#include "gesim/model/model_check_run_sections.h"

#include <algorithm>
#include <string>
#include <vector>

namespace gesim::model {

// The scenario section of a synthetic model: sizes in range, known routines.
void CheckScenario(const Model& m, StructureReport& report) {
  const Scenario& sc = *m.scenario;
  const KeyLocations& k = sc.key_where;
  const Location& w = sc.where;
  report.InRange(sc.num_sg, 0, -1, k, w, "scenario", "numSG",
                 "give the number of structural groups solved after the terminal one (6 for the "
                 "Stewart platform's legs; 0 for the terminal group alone)");
  report.InRange(
      sc.dim_t, 1, kMaxSyntheticDimension, k, w, "scenario", "dimT",
      "give the dimension of the terminal group's matrices (12 for the Stewart platform)");
  report.InRange(sc.dim_sg, 1, kMaxSyntheticDimension, k, w, "scenario", "dimSG",
                 "give the dimension of each structural group's matrices (15 for a Stewart leg)");
  report.InRange(sc.sparsity, 0, 99, k, w, "scenario", "sparsity",
                 "give the percentage of zeros of the matrices (0 dense .. 99)");
  report.InRange(sc.n_int_iter, 1, -1, k, w, "scenario", "nIntIter",
                 "give the internal iterations per group and time step (1 or more)");
  const std::string known = "solve, multiply, add";
  if (sc.routines.empty()) {
    report.Add(
        report.At(k, "routines", w), "scenario", "routines is empty: the groups would do no work",
        "list the basic routines each group runs, in order: routines: [solve, multiply, add]");
  }
  for (size_t i = 0; i < sc.routines.size(); ++i) {
    const std::string& r = sc.routines[i];
    if (r != "solve" && r != "multiply" && r != "add") {
      report.Add(report.At(k, "routines[" + std::to_string(i) + "]", report.At(k, "routines", w)),
                 "scenario", "unknown routine '" + r + "'",
                 "the routines are " + known +
                     " (solve: factorise and solve A x = b; multiply: C = A B; add: C = A + B)");
    }
  }
}

// A synthetic model runs generated matrices: mechanism elements would never be solved.
void CheckNoMechanism(const Model& m, StructureReport& report) {
  auto none = [&](bool present, const Location& first, const std::string& section) {
    if (!present) return;
    report.Add(
        first, "",
        "a synthetic model (one with a scenario) solves no mechanism, so it takes no " + section,
        "remove the " + section +
            " section, or remove scenario to make this a mechanism "
            "model");
  };
  none(!m.points.empty(), m.points.empty() ? Location() : m.points.front().where, "points");
  none(!m.vectors.empty(), m.vectors.empty() ? Location() : m.vectors.front().where, "vectors");
  none(!m.constraints.empty(), m.constraints.empty() ? Location() : m.constraints.front().where,
       "constraints");
  none(!m.drivers.empty(), m.drivers.empty() ? Location() : m.drivers.front().where, "drivers");
  none(!m.outputs.empty(), m.outputs.empty() ? Location() : m.outputs.front().where, "outputs");
}

// The groups of a synthetic model: no unknowns or equations, sizes in range.
void CheckSyntheticGroups(const Model& m, StructureReport& report) {
  for (const Group& g : m.groups) {
    if (!g.unknowns.empty()) {
      report.Add(g.unknowns_where.line > 0 ? g.unknowns_where : g.where, g.name,
                 "a group of a synthetic model owns no unknowns",
                 "remove unknowns; give the group's matrix dimension as size: N instead");
    }
    if (!g.equations.empty()) {
      report.Add(g.equations_where.line > 0 ? g.equations_where : g.where, g.name,
                 "a group of a synthetic model owns no equations",
                 "remove equations; the scenario's routines are what each group runs");
    }
    if (g.size < 0 || g.size > kMaxSyntheticDimension) {
      report.Add(g.where, g.name,
                 "size must be from 1 to " + std::to_string(kMaxSyntheticDimension) + ", not " +
                     std::to_string(g.size),
                 "give the dimension of the group's matrices, or leave size out for the scenario's "
                 "dimT (a group without predecessors) or dimSG");
    }
    if (g.sparsity < -1 || g.sparsity > 99) {
      report.Add(g.where, g.name,
                 "sparsity must be from 0 to 99, not " + std::to_string(g.sparsity),
                 "give the percentage of zeros of the group's matrices, or leave sparsity out for "
                 "the scenario's");
    }
  }
}

// The scripts section: thread pairs, GPU counts and backends the sweeps can run.
void CheckScripts(const Model& m, StructureReport& report) {
  const Scripts& sc = m.scripts;
  const KeyLocations& k = sc.key_where;
  const Location& w = sc.where;
  const bool max_ok = report.InRange(sc.max_threads, 0, kMaxThreads, k, w, "scripts", "maxThreads",
                                     "give the most threads E x I may use, or 0 for the machine's "
                                     "logical cores");
  for (size_t i = 0; i < sc.threads.size(); ++i) {
    const auto [e, t] = sc.threads[i];
    const std::string text = std::to_string(e) + "x" + std::to_string(t);
    const Location at =
        report.At(k, "threads[" + std::to_string(i) + "]", report.At(k, "threads", w));
    if (e < 1 || t < 1) {
      report.Add(at, "scripts",
                 "threads '" + text + "' needs at least 1 explicit and 1 implicit thread",
                 "write \"ExI\" with E, I >= 1 (\"1x1\" is one thread in all)");
    } else if (static_cast<long>(e) * t > long{kMaxThreads}) {
      report.Add(at, "scripts",
                 "threads '" + text + "' uses " + std::to_string(static_cast<long>(e) * t) +
                     " threads, more than the " + std::to_string(kMaxThreads) +
                     " a configuration may use in all",
                 "lower E or I so that E x I is at most " + std::to_string(kMaxThreads) +
                     ", or remove the pair");
    } else if (max_ok && sc.max_threads > 0 &&
               static_cast<long>(e) * t > static_cast<long>(sc.max_threads)) {
      report.Add(at, "scripts",
                 "threads '" + text + "' uses " + std::to_string(static_cast<long>(e) * t) +
                     " threads, more than maxThreads " + std::to_string(sc.max_threads),
                 "raise maxThreads (0: the machine's logical cores), or remove the pair");
    }
  }
  if (sc.gpus.empty()) {
    report.Add(report.At(k, "gpus", w), "scripts",
               "gpus is empty: the sweep would try no GPU count",
               "write gpus: [0] for CPU-only runs, or [0, 1] to compare with one GPU");
  }
  for (size_t i = 0; i < sc.gpus.size(); ++i) {
    if (sc.gpus[i] < 0) {
      report.Add(report.At(k, "gpus[" + std::to_string(i) + "]", report.At(k, "gpus", w)),
                 "scripts", "a GPU count must be 0 or more, not " + std::to_string(sc.gpus[i]),
                 "write gpus: [0, 1] (the GPU counts to try)");
    }
  }
  for (size_t i = 0; i < sc.backends.size(); ++i) {
    if (report.Blank(sc.backends[i])) {
      report.Add(report.At(k, "backends[" + std::to_string(i) + "]", report.At(k, "backends", w)),
                 "scripts", "a backend choice is empty",
                 "name a backend (dense-small) or one per group class "
                 "(\"terminal=dense-blis,structural=dense-small\") among the registered backends");
    }
  }
}

// The config section: the mode, threads, GPUs and backend of a run.
void CheckConfig(const Model& m, StructureReport& report) {
  const RunConfig& c = m.config;
  const KeyLocations& k = c.key_where;
  const Location& w = c.where;
  static const std::vector<std::string> modes = {"simple", "normal", "training", "autotuning"};
  if (std::find(modes.begin(), modes.end(), c.mode) == modes.end()) {
    report.Add(report.At(k, "mode", w), "config", "unknown mode '" + c.mode + "'",
               "write mode: simple (the configuration below), normal (every combination of the "
               "scripts), training or autotuning");
  }
  report.InRange(c.repetitions, 1, -1, k, w, "config", "repetitions",
                 "give the runs per combination in the normal and training modes (3)");
  const bool e_ok = report.InRange(c.explicit_threads, 1, kMaxThreads, k, w, "config",
                                   "explicitThreads", "give the threads over independent groups");
  const bool i_ok = report.InRange(c.implicit_threads, 1, kMaxThreads, k, w, "config",
                                   "implicitThreads", "give the threads inside each library call");
  if (e_ok && i_ok &&
      static_cast<long>(c.explicit_threads) * c.implicit_threads > long{kMaxThreads}) {
    report.Add(report.At(k, "implicitThreads", w), "config",
               "explicitThreads x implicitThreads = " +
                   std::to_string(static_cast<long>(c.explicit_threads) * c.implicit_threads) +
                   " threads, more than the " + std::to_string(kMaxThreads) +
                   " a configuration may use in all",
               "lower explicitThreads or implicitThreads so that their product is at most " +
                   std::to_string(kMaxThreads));
  }
  if (!c.backend.empty() && report.Blank(c.backend)) {
    report.Add(report.At(k, "backend", w), "config", "the backend choice is blank",
               "name a backend (dense-small), or leave backend out for the default");
  }
  if (report.InRange(c.gpus, 0, -1, k, w, "config", "gpus",
                     "give the number of GPUs to use (0: none)") &&
      e_ok && c.gpus > c.explicit_threads) {
    report.Add(
        report.At(k, "gpus", w), "config",
        "gpus: " + std::to_string(c.gpus) +
            " needs as many explicit threads (one drives each "
            "GPU), but explicitThreads is " +
            std::to_string(c.explicit_threads),
        "raise explicitThreads to " + std::to_string(c.gpus) + " or more, or use fewer GPUs");
  }
  if (c.gpu_interface != "device" && c.gpu_interface != "host-solve") {
    report.Add(report.At(k, "gpuInterface", w), "config",
               "unknown gpuInterface '" + c.gpu_interface + "'",
               "write gpuInterface: device (data kept on the GPU) or host-solve (factorise on the "
               "GPU, solve on the CPU)");
  }
}

}  // namespace gesim::model
