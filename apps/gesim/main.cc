// gesim: the command-line tool. Data goes to stdout or files; logs, diagnostics and progress to
// stderr. Exit codes: 0 success, 1 runtime failure (numerical or I/O), 2 usage error,
// 3 incoherent model.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "cli_messages.h"
#include "command_sweep.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/core/version.h"
#include "usage_error.h"
#ifdef GESIM_HAVE_MPI
#include <optional>

#include "gesim/distributed/mpi_session.h"
#endif

namespace gesim::cli {
namespace {

constexpr const char* kHelp =
    "usage: gesim COMMAND [ARGS...]\n"
    "\n"
    "gesim: kinematic simulation of multibody systems with the Group Equations formulation.\n"
    "\n"
    "commands:\n"
    "  new MECHANISM [--PARAM VALUE ...] -o FILE   a built-in mechanism as a model file\n"
    "  check FILE                                  the coherence check (FILE:LINE: error: ...)\n"
    "  decompose FILE [-o OUT]                     the model with its automatic groups\n"
    "  run FILE [--out DIR] [--set KEY=VALUE ...]  simulate; writes DIR/trajectory.csv and\n"
    "      [--backend NAME|CLASS=NAME|GROUP=NAME]  DIR/summary.json\n"
    "      [--mode simple|normal|training|autotuning] [--db FILE]\n"
    "                                              sweeps, training and the autotuner\n"
    "  sweep FILE --vary NAME=FROM:TO:COUNT ... --out DIR\n"
    "                                              a design study: every variant, one table\n"
    "  plot DIR [--y NAME ...] -o FILE.svg|png     chart trajectory columns against time\n"
    "  bench model FILE [--format md|json|csv]     time the time-step loop\n"
    "  bench solvers|tuning [--format md|json|csv] best backends; the autotuner's quality\n"
    "  backends [--json]                           linear-algebra backends, built and missing\n"
    "  report --db FILE [--table 2|3|5]            tables from the results database\n"
    "\n"
    "  gesim --version     version, build, backends built and missing\n"
    "  gesim COMMAND --help\n"
    "\n"
    "exit codes: 0 success, 1 numerical or I/O failure, 2 usage error, 3 incoherent model\n"
    "quick start:\n"
    "  gesim new stewart -o stewart.yaml && gesim check stewart.yaml\n"
    "  gesim run stewart.yaml --out out/stewart && gesim plot out/stewart -o legs.svg\n"
    "documentation: docs/cli.md\n";

int Version() {
  std::printf("gesim %s\nbuild: %s\n%s", kVersion, BuildDescription().c_str(),
              BackendsVersionText().c_str());
  return kExitOk;
}

int Dispatch(const std::vector<std::string>& argv) {
  if (argv.empty()) {
    std::fputs(kHelp, stderr);
    return kExitUsage;
  }
  const std::string& command = argv.front();
  const Arguments rest(argv.begin() + 1, argv.end());
  if (command == "-h" || command == "--help" || command == "help") {
    std::fputs(kHelp, stdout);
    return kExitOk;
  }
  if (command == "--version" || command == "-V" || command == "version") return Version();
  if (command == "new") return CommandNew(rest);
  if (command == "check") return CommandCheck(rest);
  if (command == "decompose") return CommandDecompose(rest);
  if (command == "run") return CommandRun(rest);
  if (command == "sweep") return CommandSweep(rest);
  if (command == "plot") return CommandPlot(rest);
  if (command == "bench") return CommandBench(rest);
  if (command == "backends") return CommandBackends(rest);
  if (command == "report") return CommandReport(rest);
  throw UsageError(
      "unknown command '" + command +
      "'; commands: new, check, decompose, run, sweep, plot, bench, backends, report; see "
      "'gesim --help'");
}

}  // namespace
}  // namespace gesim::cli

namespace gesim::cli {
namespace {

int DispatchAndReport(const std::vector<std::string>& args) {
  try {
    return Dispatch(args);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "gesim: usage error: %s\n", e.what());
    return kExitUsage;
  } catch (const ArgumentError& e) {  // a value the library refused, in the CLI's words
    std::fprintf(stderr, "gesim: usage error: %s\n", InCliTerms(e).c_str());
    return kExitUsage;
  } catch (const ModelError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return kExitIncoherent;
  } catch (const NumericalError& e) {
    std::fprintf(stderr, "gesim: numerical failure: %s\n", e.what());
    return kExitFailure;
  } catch (const InputError& e) {  // an unreadable model file: the CLI says how to make one
    std::string text = e.what();
    if (text.size() >= 16 && text.compare(text.size() - 16, 16, "; check the path") == 0) {
      text += " (create a model with 'gesim new')";
    }
    std::fprintf(stderr, "gesim: error: %s\n", text.c_str());
    return kExitFailure;
  } catch (const Error& e) {
    std::fprintf(stderr, "gesim: error: %s\n", e.what());
    return kExitFailure;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "gesim: error: out of memory; try a smaller model or fewer steps\n");
    return kExitFailure;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gesim: internal error: %s; please report it\n", e.what());
    return kExitFailure;
  }
}

}  // namespace
}  // namespace gesim::cli

int main(int argc, char** argv) {
  using namespace gesim;
  using namespace gesim::cli;
#ifdef GESIM_HAVE_MPI
  // MPI only under mpirun (gesim/distributed/mpi_launch.h): a plain gesim never calls MPI_Init.
  std::optional<distributed::MpiSession> mpi;
  try {
    mpi.emplace(&argc, &argv);
  } catch (const Error& e) {
    std::fprintf(stderr, "gesim: error: %s\n", e.what());
    return kExitFailure;
  }
#endif
  const std::vector<std::string> args(argv + 1, argv + argc);
#ifdef GESIM_HAVE_MPI
  // Only design studies and the normal and training sweeps are spread over ranks; any other
  // command would run whole on every rank, each writing the same files. `gesim run` checks its
  // mode itself (command_run.cc).
  if (mpi->distributed() && (args.empty() || (args.front() != "sweep" && args.front() != "run"))) {
    if (mpi->rank() == 0) {
      std::fprintf(stderr,
                   "gesim: usage error: under mpirun only 'gesim sweep' and 'gesim run --mode "
                   "normal|training' run over the ranks; run 'gesim %s' without mpirun "
                   "(docs/scaling.md)\n",
                   args.empty() ? "" : args.front().c_str());
    }
    mpi->MarkPeersReleased();  // no rank waits for another
    return kExitUsage;
  }
#endif
  const int rc = DispatchAndReport(args);
#ifdef GESIM_HAVE_MPI
  // A rank that fails while the others may still wait for its messages ends the whole job
  // rather than leaving it hanging.
  if (rc != kExitOk && mpi->distributed() && !mpi->peers_released()) mpi->Abort(rc);
#endif
  return rc;
}
