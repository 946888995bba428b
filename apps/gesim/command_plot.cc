// gesim plot DIR [--y NAME ...] -o FILE.svg: trajectory columns against time.
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "args.h"
#include "commands.h"
#include "exit_codes.h"
#include "gesim/core/argument_error.h"
#include "gesim/core/atomic_file.h"
#include "gesim/core/error.h"
#include "gesim/output/cairo_plot.h"
#include "gesim/output/study_plot.h"
#include "gesim/output/study_table.h"
#include "gesim/output/svg_plot.h"
#include "gesim/output/trajectory_file.h"
#include "usage_error.h"

namespace gesim::cli {

namespace {

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string Lower(std::string text) {
  for (char& c : text) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return text;
}

// A bare NAME means q:NAME; q:, v: and a: prefixes pass through.
std::string ColumnName(const std::string& name) {
  if (name == "t" || name.rfind("q:", 0) == 0 || name.rfind("v:", 0) == 0 ||
      name.rfind("a:", 0) == 0) {
    return name;
  }
  return "q:" + name;
}

// The model's outputs and name, when DIR holds the run's summary.json.
struct RunInfo {
  std::vector<std::string> outputs;
  std::string model;
  bool found = false;
};

RunInfo ReadRunInfo(const std::filesystem::path& dir) {
  RunInfo info;
  const auto path = dir / "summary.json";
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return info;
  try {
    const auto j = nlohmann::json::parse(ReadFile(path.string()));
    for (const auto& o : j.at("outputs")) info.outputs.push_back(o.get<std::string>());
    info.model = j.at("model").at("name").get<std::string>();
    info.found = true;
  } catch (const std::exception&) {
    // A damaged summary only costs the defaults; the trajectory is what is plotted.
  }
  return info;
}

// --size WxH into `options` (unchanged without it).
void SetSize(const Args& args, output::PlotOptions* options) {
  if (!args.Has("size")) return;
  const std::string size = args.Value("size");
  const std::size_t x = size.find('x');
  if (x == std::string::npos) {
    throw UsageError("gesim plot: --size needs WIDTHxHEIGHT (e.g. 1280x720), not '" + size + "'");
  }
  options->width = ParseInt("--size width", size.substr(0, x), 200);
  options->height = ParseInt("--size height", size.substr(x + 1), 150);
  if (options->width > 10000 || options->height > 10000) {
    throw UsageError("gesim plot: --size " + size + " is too large (at most 10000x10000)");
  }
}

// DIR/study.csv of 'gesim sweep': columns (--y, default the first output's max) against the
// varied quantity as lines, or one column over two as a heat map, the failed variants marked.
int PlotStudy(const std::filesystem::path& csv, const std::vector<std::string>& ys,
              const std::string& out, bool png, output::PlotOptions options) {
  const output::StudyTable table = output::ReadStudyCsv(csv.string());
  const std::vector<std::string> columns =
      !ys.empty() ? ys
                  : std::vector<std::string>{
                        table.outputs.empty() ? "max_residual" : table.outputs.front() + ":max"};
  output::Chart chart;
  try {
    chart = output::LayOutStudyChart(table, columns, options);
  } catch (const ArgumentError& e) {
    throw UsageError("gesim plot: " + csv.string() + ": " + e.what());
  }
  if (png) {
    WriteFileAtomically(out, output::RenderPng(chart));
  } else {
    WriteFileAtomically(out, output::RenderSvg(chart));
  }
  std::string names;
  for (const auto& c : columns) names += (names.empty() ? "" : ", ") + c;
  std::fprintf(stderr, "gesim plot: wrote %s (%s of %zu variants)\n", out.c_str(), names.c_str(),
               table.rows.size());
  return kExitOk;
}

}  // namespace

int CommandPlot(const Arguments& arguments) {
  ArgParser parser(
      "gesim plot", "DIR [--y NAME ...] [-o FILE.svg|FILE.png]",
      "Draws columns of DIR/trajectory.csv or DIR/trajectory.h5 (written by 'gesim run'; the "
      "newer when both are there) against time as an SVG "
      "or PNG chart. NAME is a column (q:B.x, v:leg1_length, a:B.x) or a bare name, meaning "
      "q:NAME. "
      "Without --y: the positions of every output of the model. DIR may also be the trajectory "
      "file itself (CSV or HDF5, told apart by its content). A folder of 'gesim sweep' "
      "(DIR/study.csv) gives the study's chart instead: --y "
      "names its columns (OUTPUT:min, OUTPUT:max, OUTPUT:final, max_residual; default: the "
      "first output's max), drawn against the varied quantity (a line each) or, one of them, "
      "over the two (a heat map), failed variants marked.");
  parser.Option("y", 0, "NAME", "a column to draw", true)
      .Option("output", 'o', "FILE.svg|FILE.png",
              "the chart to write, SVG or PNG by the extension (default: DIR/plot.svg)")
      .Option("size", 0, "WxH", "the chart's size in pixels (default 960x540)")
      .Option("title", 0, "TEXT", "the chart's title (default: the model's name)")
      .Positionals(1, 1, "DIR (the folder 'gesim run --out DIR' wrote)")
      .Epilog(
          "example:\n  gesim plot out/stewart --y leg1_length --y v:leg1_length "
          "-o legs.svg");
  const Args args = parser.Parse(arguments);
  if (args.help) {
    std::fputs(parser.Help().c_str(), stdout);
    return kExitOk;
  }
  const std::filesystem::path input = args.positional.front();
  std::error_code ec;
  const bool is_file = std::filesystem::is_regular_file(input, ec);
  const std::filesystem::path dir = is_file ? input.parent_path() : input;
  // The trajectory of either format; DIR/trajectory.csv names the missing one in messages.
  const std::string found = is_file ? input.string() : output::FindTrajectory(input.string());
  const std::filesystem::path csv =
      !found.empty() ? std::filesystem::path(found) : input / "trajectory.csv";
  const std::string out = args.Value(
      "output", (dir.empty() ? std::filesystem::path("plot.svg") : dir / "plot.svg").string());
  const bool png = EndsWith(Lower(out), ".png");
  if (!png && !EndsWith(Lower(out), ".svg")) {
    throw UsageError("gesim plot: -o " + out + ": name the chart FILE.svg or FILE.png");
  }
  RequireWritableFilePath(out);  // a device or FIFO is refused before the chart is drawn
  if (!is_file && found.empty() && std::filesystem::is_regular_file(dir / "study.csv", ec)) {
    output::PlotOptions options;
    SetSize(args, &options);
    options.title = args.Value("title");
    return PlotStudy(dir / "study.csv", args.Values("y"), out, png, options);
  }
  if (!std::filesystem::is_regular_file(csv, ec)) {
    throw InputError(csv.string() + ": no trajectory here; run 'gesim run MODEL --out " +
                     dir.string() + "' first");
  }
  const output::TrajectoryTable table = output::ReadTrajectory(csv.string());
  const RunInfo info = ReadRunInfo(dir);

  const std::vector<std::string> given = args.Values("y");
  std::vector<std::string> ys;
  for (const auto& name : given) ys.push_back(ColumnName(name));
  if (ys.empty()) {
    for (const auto& o : info.outputs) ys.push_back("q:" + o);
    if (ys.empty()) {
      // No summary or no outputs: the first few position columns.
      for (const auto& name : table.names) {
        if (name.rfind("q:", 0) == 0 && ys.size() < 6) ys.push_back(name);
      }
    }
    if (ys.empty()) {
      throw UsageError("gesim plot: " + csv.string() + " has no q: columns; name them with --y");
    }
  }
  for (std::size_t i = 0; i < ys.size(); ++i) {
    if (table.Find(ys[i]) >= 0) continue;
    std::string available;
    int shown = 0;
    for (const auto& name : table.names) {
      if (name == "t") continue;
      if (shown++ == 8) {
        available += ", ... (" + std::to_string(table.names.size() - 1) + " in all)";
        break;
      }
      available += (available.empty() ? "" : ", ") + name;
    }
    throw UsageError("gesim plot: " + csv.string() + " has no column '" + ys[i] + "'" +
                     (i < given.size() && ys[i] != given[i] ? " (from --y " + given[i] + ")" : "") +
                     "; available: " + available);
  }

  output::PlotOptions options;
  SetSize(args, &options);
  options.title = args.Value("title", info.model.empty() ? dir.filename().string() : info.model);
  if (png) {
    output::PlotPng(table, ys, out, options);
  } else {
    output::PlotSvg(table, ys, out, options);
  }
  std::fprintf(stderr, "gesim plot: wrote %s (%zu series, %zu points each)\n", out.c_str(),
               ys.size(), table.rows());
  return kExitOk;
}

}  // namespace gesim::cli
