// gesim check FILE: the coherence check (structure, then numerics when the structure is clean).
#include <algorithm>
#include <cstdio>
#include <string>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/kinematics/system.h"
#include "gesim/run/run_memory.h"
#include "gesim/synthetic/synthetic_system.h"
#include "gesim/tuning/runnable_model.h"
#include "model_input.h"

namespace gesim::cli {

namespace {

// The groups of a model decomposed automatically (it has no groups, or `groups: auto`): the DAG's
// levels with their widths (runs of equal widths as "W x N", so that a chain of 10 000 loops
// stays one line), then the groups by level with their sizes, the first kMaxListed of them.
void PrintAutomaticGroups(const kinematics::System& system) {
  constexpr std::size_t kMaxListed = 100;
  if (!system.model().groups.empty()) return;
  const auto levels = system.levels();
  std::string widths;
  for (std::size_t l = 0; l < levels.size();) {
    std::size_t run = 1;
    while (l + run < levels.size() && levels[l + run].size() == levels[l].size()) ++run;
    widths += (widths.empty() ? "" : ", ") + std::to_string(levels[l].size()) +
              (run > 1 ? " x " + std::to_string(run) : "");
    l += run;
  }
  std::printf("automatic groups: %zu in %zu level%s (widths %s)\n", system.groups().size(),
              levels.size(), levels.size() == 1 ? "" : "s", widths.c_str());
  std::size_t listed = 0;
  for (std::size_t l = 0; l < levels.size() && listed < kMaxListed; ++l) {
    for (int g : levels[l]) {
      if (listed == kMaxListed) break;
      ++listed;
      const auto& group = system.groups()[g];
      std::printf("  level %zu: %s (%zu unknown coordinate%s)\n", l, group.name.c_str(),
                  group.unknowns.size(), group.unknowns.size() == 1 ? "" : "s");
    }
  }
  if (system.groups().size() > kMaxListed) {
    std::printf("  ... %zu more ('gesim decompose' writes them all)\n",
                system.groups().size() - kMaxListed);
  }
}

// The second line of a coherent model: its run's steps and memory with the config section's
// threads; a run that would not fit the machine exits 1 (before anything is allocated), as
// 'gesim run' refuses it.
int ReportEstimate(const tuning::RunnableModel& model, const std::string& file, bool allow_large) {
  exec::Configuration threads;
  threads.explicit_threads = std::max(1, model.model().config.explicit_threads);
  threads.implicit_threads = std::max(1, model.model().config.implicit_threads);
  // As `gesim run` runs it: the trajectory streamed to its file.
  const run::MemoryEstimate estimate = run::EstimateMemory(model, threads, false);
  const double machine = run::MachineMemoryBytes();
  std::printf("%s: estimate: %d step%s, memory %s; this machine has %s\n", file.c_str(),
              estimate.steps, estimate.steps == 1 ? "" : "s", run::Describe(estimate).c_str(),
              machine > 0.0 ? run::FormatBytes(machine).c_str() : "an unknown amount");
  const std::string why = run::MemoryRefusal(model, estimate, machine);
  if (why.empty()) return kExitOk;
  if (allow_large) {
    std::fprintf(stderr, "%s: warning: %s\n", file.c_str(), why.c_str());
    return kExitOk;
  }
  std::fprintf(stderr, "%s: error: %s (--allow-large)\n", file.c_str(), why.c_str());
  return kExitFailure;
}

}  // namespace

int CommandCheck(const Arguments& arguments) {
  ArgParser parser(
      "gesim check", "FILE [--set KEY=VALUE ...]",
      "Checks that a model file is coherent: it reads, every reference resolves, numbers are "
      "finite and in range, every coordinate and equation is in exactly one group, groups are "
      "square, the DAG has no cycle and respects what each group uses, the drivers match the "
      "mobility, and the initial configuration assembles at t = 0.\n"
      "Each problem is printed on stderr as FILE:LINE: error: what is wrong; how to fix it.\n"
      "A coherent model gets two lines on stdout: what it is, then the estimate of a run "
      "(steps, memory: matrices, factorisations, trajectory, threads, against this machine's "
      "memory). A mechanism without groups (or with 'groups: auto') is decomposed "
      "automatically; its groups follow, by level.\n"
      "Exit code 0 when coherent, 3 when not, 1 when the file cannot be read or the run would "
      "not fit this machine's memory (unless --allow-large).");
  parser
      .Option("set", 0, "KEY=VALUE", "override a setting or a parameter, as 'gesim run' does", true)
      .Flag("allow-large", 0,
            "report a run that would not fit this machine's memory without failing (as 'gesim "
            "run --allow-large' runs it)")
      .Positionals(1, 1, "FILE (the model file to check)");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  const std::string file = args.positional.front();
  const Overrides overrides = ParseOverrides(args.Values("set"));
  const CheckedModel checked = ReadAndCheck(file, overrides);
  PrintDiagnostics(checked.diagnostics, file);
  if (!checked.coherent()) {
    int errors = 0;
    for (const auto& d : checked.diagnostics) errors += d.severity == Diagnostic::Severity::kError;
    std::fprintf(stderr, "%s: incoherent: %d error%s\n", file.c_str(), errors,
                 errors == 1 ? "" : "s");
    return kExitIncoherent;
  }
  const tuning::RunnableModel runnable = tuning::RunnableModel::Compile(checked.model, file);
  if (const synthetic::SyntheticSystem* scenario = runnable.synthetic_system()) {
    int depth = 0;
    for (const auto& g : scenario->groups()) depth = std::max(depth, g.level + 1);
    const std::size_t groups = scenario->groups().size();
    std::printf("%s: coherent: synthetic scenario, %zu group%s, DAG depth %d, %d steps\n",
                file.c_str(), groups, groups == 1 ? "" : "s", depth, scenario->step_count());
  } else {
    const kinematics::System& system = *runnable.system();
    int unknowns = 0;
    for (const auto& c : system.coordinates()) unknowns += c.fixed ? 0 : 1;
    const auto levels = system.levels();
    const std::size_t groups = system.groups().size();
    std::printf("%s: coherent: %d coordinate%s, %zu group%s, DAG depth %zu\n", file.c_str(),
                unknowns, unknowns == 1 ? "" : "s", groups, groups == 1 ? "" : "s", levels.size());
  }
  const int status = ReportEstimate(runnable, file, args.Has("allow-large"));
  if (const kinematics::System* system = runnable.system()) PrintAutomaticGroups(*system);
  return status;
}

}  // namespace gesim::cli
