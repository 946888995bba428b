// gesim report --db FILE [--table 2|3|5] [--format md|csv|json] [--model NAME|HASH]: the source
// paper's Tables 2, 3 and 5 from the results database (tuning/report.h).
#include <cstdio>
#include <string>
#include <vector>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/core/error.h"
#include "gesim/store/database.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/report.h"
#include "gesim/tuning/table.h"
#include "usage_error.h"

namespace gesim::cli {

int CommandReport(const Arguments& arguments) {
  ArgParser parser(
      "gesim report", "--db FILE [--table 2|3|5] [--format md|csv|json] [--model NAME|HASH]",
      "Tables from the results database, this machine's records only unless --all-machines:\n"
      "  2  the best backend per matrix size and sparsity (training samples of factorisation + "
      "solve, one implicit thread and the most trained)\n"
      "  3  the lowest time of every configuration per model and scenario (runs)\n"
      "  5  the autotuned configuration against the measured optimum of the normal mode for the "
      "same model, with the deviation in percent\n"
      "Data on stdout.");
  parser.Option("db", 0, "FILE", "the results database (required)")
      .Option("table", 0, "2|3|5", "one table (default: all three)", true)
      .Option("format", 0, "md|csv|json", "output format (default md)")
      .Option("model", 0, "NAME|HASH",
              "runs of one model: its name or a prefix of its hash "
              "(6 hex digits or more)")
      .Flag("all-machines", 0, "include the records of other machines")
      .Positionals(0, 0, "")
      .Epilog("example:\n  gesim report --db gesim.db --table 5 --format csv");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  if (!args.Has("db")) {
    throw UsageError("gesim report: say which database with --db FILE; see 'gesim report --help'");
  }
  const tuning::TableFormat format =
      tuning::ParseTableFormat(args.Value("format", "md"), "--format");
  std::vector<int> tables;
  for (const auto& t : args.Values("table")) {
    if (t != "2" && t != "3" && t != "5") {
      throw UsageError("gesim report: --table must be 2, 3 or 5, not '" + t + "'");
    }
    tables.push_back(std::stoi(t));
  }
  if (tables.empty()) tables = {2, 3, 5};
  const std::string path = args.Value("db");
  const bool all = args.Has("all-machines");
  // A report writes nothing: a read-only file or folder, or one another user owns, reads too.
  const store::Database db =
      store::Database::OpenForReading(path, tuning::ThisMachineFingerprint());
  store::RunFilter filter;
  filter.this_machine_only = !all;
  const std::vector<store::RunRecord> runs =
      tuning::RunsOfModel(db.Runs(filter), args.Value("model"));
  std::vector<tuning::Table> out;
  for (int t : tables) {
    if (t == 2) out.push_back(tuning::BestBackendTable(db.TrainingSamples(all)));
    if (t == 3) out.push_back(tuning::LowestTimeTable(runs));
    if (t == 5) out.push_back(tuning::AutotunedTable(runs));
  }
  std::fputs(tuning::FormatTables(out, format).c_str(), stdout);
  return kExitOk;
}

}  // namespace gesim::cli
