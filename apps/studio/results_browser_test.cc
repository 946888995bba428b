#include "results_browser.h"

#include <gtest/gtest.h>

#include <QBarCategoryAxis>
#include <QBoxPlotSeries>
#include <QBoxSet>
#include <QChart>
#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QLineSeries>
#include <QScatterSeries>
#include <QTabWidget>
#include <QTableView>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "csv_export.h"
#include "gesim/core/atomic_file.h"
#include "gesim/core/text.h"
#include "gesim/kinematics/simulation.h"
#include "gesim/kinematics/system.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/output/trajectory_recorder.h"
#include "gesim/store/database.h"
#include "gesim/store/sqlite_connection.h"
#include "gesim/synthetic/synthetic_system.h"
#include "gesim/tuning/configuration_space.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "gesim/tuning/normal_mode.h"
#include "gesim/tuning/runnable_model.h"
#include "main_window.h"
#include "results_table_model.h"
#include "studio_test_app.h"
#include "timing_chart.h"

namespace gesim::studio {
namespace {

using Table = ResultsBrowser::Table;

// A field with a comma and a double quote, stored as a training job's name.
const char* const kAwkwardJob = "job \"a\", with comma";
// A backend choice with a comma in it (configuration keys and backends carry it).
const char* const kMixedBackend = "terminal=dense-small,structural=sparse-klu";

// Two synthetic scenarios as tests of the tuning module make them (milliseconds per run).
model::Model Scenario(const std::string& name, int groups, std::vector<std::string> backends) {
  synthetic::ScenarioParameters p;
  p.scenario.num_sg = groups;
  p.scenario.dim_t = 8;
  p.scenario.dim_sg = 6;
  p.scenario.sparsity = 60;
  p.t_incr = 0.001;
  p.t_end = 0.004;
  p.name = name;
  model::Model m = synthetic::MakeScenarioModel(p);
  m.scripts.max_threads = 1;
  m.scripts.threads = {{1, 1}};
  m.scripts.backends = std::move(backends);
  return m;
}

void Sweep(const model::Model& m, const std::string& folder, store::Database& db, int repetitions) {
  const auto model = tuning::RunnableModel::Compile(m, folder + "/" + m.name + ".yaml");
  tuning::SpaceContext context = tuning::MachineSpaceContext();
  context.logical_cores = 1;  // the same configurations on any machine
  context.gpus_present = 0;
  const tuning::ConfigurationSpace space = tuning::EnumerateConfigurations(m.scripts, context);
  tuning::SweepOptions options;
  options.repetitions = repetitions;
  tuning::RunNormalSweep(model, space, db, options);
}

// A real database, made once: "tiny" with two configurations x 2 repetitions, "other" with one
// configuration (shared with tiny) x 1, and one training job.
const QString& TestDatabase() {
  static const QString path = [] {
    const QString file = TempPath("results/gesim.db");
    QDir().mkpath(QFileInfo(file).absolutePath());
    const std::string folder = QFileInfo(file).absolutePath().toStdString();
    store::Database db =
        store::Database::Open(file.toStdString(), tuning::ThisMachineFingerprint());
    Sweep(Scenario("tiny", 2, {"dense-small", kMixedBackend}), folder, db, 2);
    Sweep(Scenario("other", 1, {"dense-small"}), folder, db, 1);
    store::TrainingSample sample;
    sample.routine = "factorisation";
    sample.size = 40;
    sample.sparsity = 90;
    sample.pattern = "banded";
    sample.backend = "dense-small";
    sample.seconds = 1.25e-5;
    sample.calls = 31;
    store::TrainingSample second = sample;
    second.size = 80;
    second.seconds = 4.5e-5;
    db.InsertTrainingSamples(kAwkwardJob, {sample, second});
    return file;
  }();
  return path;
}

std::vector<store::RunRecord> StoredRuns() {
  store::Database db =
      store::Database::Open(TestDatabase().toStdString(), tuning::ThisMachineFingerprint());
  return db.Runs({.this_machine_only = false});
}

QString Cell(const QAbstractItemModel* model, int row, int column) {
  return model->data(model->index(row, column), Qt::EditRole).toString();
}

int Column(const ResultsTableModel* model, const QString& header) {
  const int c = static_cast<int>(model->headers().indexOf(header));
  EXPECT_GE(c, 0) << header.toStdString();
  return c;
}

template <typename Series>
Series* FindSeries(QChart* chart, const QString& name) {
  for (QAbstractSeries* s : chart->series()) {
    if (s->name() == name) return qobject_cast<Series*>(s);
  }
  return nullptr;
}

TEST(ResultsBrowserTest, ShowsExactlyTheStoredRunsAndConfigurations) {
  EnsureApplication();
  const std::vector<store::RunRecord> stored = StoredRuns();
  ASSERT_EQ(stored.size(), 5u);
  std::set<std::string> keys;
  for (const auto& r : stored) keys.insert(r.key.configuration);
  ASSERT_EQ(keys.size(), 2u);  // dense-small shared by both models, and the mixed backend

  ResultsBrowser browser;
  QString error;
  ASSERT_TRUE(browser.OpenDatabase(TestDatabase(), &error)) << error.toStdString();
  EXPECT_EQ(browser.table(Table::kRuns)->rowCount(), 5);
  EXPECT_EQ(browser.table(Table::kConfigurations)->rowCount(), 2);
  EXPECT_EQ(browser.table(Table::kTrainingSamples)->rowCount(), 2);
  std::set<QString> shown;
  const auto* configurations = browser.table(Table::kConfigurations);
  for (int r = 0; r < configurations->rowCount(); ++r) {
    shown.insert(Cell(configurations, r, Column(configurations, "configuration")));
    EXPECT_EQ(Cell(configurations, r, Column(configurations, "GPUs")), "0");
  }
  std::set<QString> expected;
  for (const auto& k : keys) expected.insert(QString::fromStdString(k));
  EXPECT_EQ(shown, expected);

  // The filters: one model, then one scenario.
  browser.SetFilter({.model = "tiny"});
  EXPECT_EQ(browser.table(Table::kRuns)->rowCount(), 4);
  EXPECT_EQ(browser.table(Table::kConfigurations)->rowCount(), 2);
  std::string other_scenario;
  for (const auto& r : stored) {
    if (r.model_name == "other") other_scenario = r.scenario;
  }
  ASSERT_FALSE(other_scenario.empty());
  browser.SetFilter({.scenario = other_scenario});
  EXPECT_EQ(browser.table(Table::kRuns)->rowCount(), 1);
  EXPECT_EQ(browser.table(Table::kConfigurations)->rowCount(), 1);
  browser.SetFilter({.scenario = ""});  // mechanisms only: there are none
  EXPECT_EQ(browser.table(Table::kRuns)->rowCount(), 0);
  browser.SetFilter({});
  EXPECT_EQ(browser.table(Table::kRuns)->rowCount(), 5);
}

TEST(ResultsBrowserTest, TimingChartHasOnePointPerConfigurationAtItsMean) {
  EnsureApplication();
  // The means, computed from the store's own reading of the runs.
  std::map<std::string, std::vector<double>> times;
  for (const auto& r : StoredRuns()) {
    if (r.model_name == "tiny" && r.ok) times[r.key.configuration].push_back(r.wall_seconds);
  }
  ASSERT_EQ(times.size(), 2u);

  ResultsBrowser browser;
  QString error;
  ASSERT_TRUE(browser.OpenDatabase(TestDatabase(), &error)) << error.toStdString();
  browser.SetFilter({.model = "tiny"});
  QChart* chart = browser.timing_chart();
  ASSERT_NE(chart, nullptr);
  auto* mean = FindSeries<QScatterSeries>(chart, kMeanSeriesName);
  auto* range = FindSeries<QBoxPlotSeries>(chart, kRangeSeriesName);
  ASSERT_NE(mean, nullptr);
  ASSERT_NE(range, nullptr);
  ASSERT_EQ(mean->count(), 2);
  ASSERT_EQ(range->count(), 2);
  auto* axis = qobject_cast<QBarCategoryAxis*>(chart->axes(Qt::Horizontal).value(0));
  ASSERT_NE(axis, nullptr);
  ASSERT_EQ(axis->count(), 2);
  for (int i = 0; i < 2; ++i) {
    const std::string key = axis->at(i).toStdString();
    ASSERT_TRUE(times.contains(key)) << key;
    const std::vector<double>& t = times[key];
    double sum = 0.0, low = INFINITY, high = -INFINITY;
    for (double s : t) {
      sum += s;
      low = std::min(low, s);
      high = std::max(high, s);
    }
    EXPECT_EQ(mean->at(i).x(), i);
    EXPECT_NEAR(mean->at(i).y(), sum / static_cast<double>(t.size()), 1e-12) << key;
    QBoxSet* box = range->boxSets().at(i);
    EXPECT_NEAR(box->at(QBoxSet::LowerExtreme), low, 1e-12);
    EXPECT_NEAR(box->at(QBoxSet::UpperExtreme), high, 1e-12);
    EXPECT_EQ(box->label().toStdString(), key);
  }
}

TEST(ResultsBrowserTest, SelectedRunShowsTheGroupAndRoutineTimesStored) {
  EnsureApplication();
  const std::vector<store::RunRecord> stored = StoredRuns();
  ResultsBrowser browser;
  QString error;
  ASSERT_TRUE(browser.OpenDatabase(TestDatabase(), &error)) << error.toStdString();
  for (const store::RunRecord& run : stored) {
    ASSERT_TRUE(browser.SelectRun(run.id));
    EXPECT_EQ(browser.selected_run(), run.id);
    const ResultsTableModel* groups = browser.table(Table::kGroupTimings);
    ASSERT_EQ(groups->rowCount(), static_cast<int>(run.groups.size()));
    ASSERT_FALSE(run.groups.empty());
    std::map<std::pair<QString, QString>, std::pair<double, long>> shown;
    double shown_sum = 0.0;
    for (int r = 0; r < groups->rowCount(); ++r) {
      const QString group = Cell(groups, r, Column(groups, "group"));
      const QString routine = Cell(groups, r, Column(groups, "routine"));
      const double seconds = groups->rows()[r][Column(groups, "seconds")].toDouble();
      const long calls = groups->rows()[r][Column(groups, "calls")].toLongLong();
      shown[{group, routine}] = {seconds, calls};
      shown_sum += seconds;
    }
    double stored_sum = 0.0;
    for (const store::GroupTimingRecord& g : run.groups) {
      const auto found =
          shown.find({QString::fromStdString(g.group), QString::fromStdString(g.routine)});
      ASSERT_NE(found, shown.end()) << g.group << " " << g.routine;
      EXPECT_EQ(found->second.first, g.seconds);
      EXPECT_EQ(found->second.second, g.calls);
      stored_sum += g.seconds;
    }
    EXPECT_NEAR(shown_sum, stored_sum, 1e-15);
  }
}

TEST(ResultsBrowserTest, ExportedCsvReadsBackToTheSameCells) {
  EnsureApplication();
  ResultsBrowser browser;
  QString error;
  ASSERT_TRUE(browser.OpenDatabase(TestDatabase(), &error)) << error.toStdString();
  for (Table which : {Table::kRuns, Table::kConfigurations, Table::kTrainingSamples}) {
    const QString path = TempPath(QStringLiteral("export-%1.csv").arg(static_cast<int>(which)));
    QString asked;
    browser.set_export_path_question([&](const QString& suggested) {
      asked = suggested;
      return path;
    });
    ASSERT_TRUE(browser.ExportTableAsked(which));
    EXPECT_TRUE(asked.endsWith(".csv")) << asked.toStdString();
    QList<QStringList> rows;
    ASSERT_TRUE(ParseCsv(QString::fromStdString(ReadFile(path.toStdString())), &rows, &error))
        << error.toStdString();
    const QAbstractItemModel* shown = browser.shown_table(which);
    ASSERT_EQ(rows.size(), shown->rowCount() + 1);
    EXPECT_EQ(rows[0], browser.table(which)->headers());
    for (int r = 0; r < shown->rowCount(); ++r) {
      ASSERT_EQ(rows[r + 1].size(), shown->columnCount());
      for (int c = 0; c < shown->columnCount(); ++c) {
        EXPECT_EQ(rows[r + 1][c], Cell(shown, r, c)) << r << "," << c;
      }
    }
  }
  // The awkward fields are there, read back whole, and quoted in the file as RFC 4180 asks.
  const QString samples = QString::fromStdString(ReadFile(
      TempPath(QStringLiteral("export-%1.csv").arg(static_cast<int>(Table::kTrainingSamples)))
          .toStdString()));
  EXPECT_TRUE(samples.contains(QStringLiteral("\"job \"\"a\"\", with comma\"")))
      << samples.toStdString();
  const QString configurations = QString::fromStdString(ReadFile(
      TempPath(QStringLiteral("export-%1.csv").arg(static_cast<int>(Table::kConfigurations)))
          .toStdString()));
  EXPECT_TRUE(configurations.contains(QStringLiteral("\"") + kMixedBackend + "\""));
  QList<QStringList> rows;
  ASSERT_TRUE(ParseCsv(samples, &rows, &error));
  EXPECT_EQ(rows[1][1], kAwkwardJob);

  // Cancelled: nothing written.
  browser.set_export_path_question([](const QString&) { return QString(); });
  EXPECT_FALSE(browser.ExportTableAsked(Table::kRuns));
}

TEST(ResultsBrowserTest, CsvQuotingFollowsRfc4180) {
  QList<QStringList> rows;
  QString error;
  // The quoting FormatCsv uses (core's CsvField, over UTF-8) reads back through ParseCsv.
  const QString awkward = QString::fromUtf8("Z\u00fcrich, \"\u03bc\"\r\nline");
  ASSERT_TRUE(ParseCsv(QString::fromStdString(gesim::CsvField(awkward.toStdString())) + "\r\n",
                       &rows, &error));
  ASSERT_EQ(rows.size(), 1);
  EXPECT_EQ(rows[0], QStringList{awkward});
  ASSERT_TRUE(ParseCsv("a,\"b,\"\"c\"\"\",\r\n\"x\ny\",,z\r\n", &rows, &error));
  ASSERT_EQ(rows.size(), 2);
  EXPECT_EQ(rows[0], (QStringList{"a", "b,\"c\"", ""}));
  EXPECT_EQ(rows[1], (QStringList{"x\ny", "", "z"}));
  EXPECT_FALSE(ParseCsv("a,\"open\r\n", &rows, &error));
  EXPECT_TRUE(error.contains("never closed")) << error.toStdString();
  EXPECT_FALSE(ParseCsv("\"a\"b\r\n", &rows, &error));
}

// A trajectory.csv as gesim run --mode simple writes it: slider-crank, solved step by step.
QString SliderCrankTrajectory(int* rows, std::vector<std::string>* names,
                              std::vector<double>* first_column) {
  const model::Model m = mechanisms::MakeMechanism("slider-crank");
  const auto system = kinematics::System::Compile(m);
  kinematics::Simulation sim(system);
  output::TrajectoryRecorder recorder(system, sim.step_count());
  EXPECT_TRUE(sim.Initialise().ok());
  recorder.Record(sim);
  for (int k = 0; k < sim.step_count(); ++k) {
    EXPECT_TRUE(sim.Step().ok());
    recorder.Record(sim);
  }
  const QString path = TempPath("slider-crank/trajectory.csv");
  QDir().mkpath(QFileInfo(path).absolutePath());
  recorder.WriteCsv(path.toStdString());
  *rows = recorder.rows();
  *names = recorder.column_names();
  first_column->clear();
  for (int r = 0; r < recorder.rows(); ++r) first_column->push_back(recorder.row(r)[1]);
  return path;
}

TEST(ResultsBrowserTest, TrajectoryChartHasOnePointPerTimeStep) {
  EnsureApplication();
  int rows = 0;
  std::vector<std::string> names;
  std::vector<double> first;
  const QString path = SliderCrankTrajectory(&rows, &names, &first);
  ASSERT_GT(rows, 10);
  ASSERT_GE(names.size(), 4u);

  ResultsBrowser browser;
  QString error;
  ASSERT_TRUE(browser.ShowTrajectory(path, &error)) << error.toStdString();
  EXPECT_EQ(browser.trajectory_column_names().size(), static_cast<qsizetype>(names.size() - 1));
  const QStringList defaults = browser.trajectory_columns();
  ASSERT_EQ(defaults.size(), 3);
  EXPECT_EQ(defaults[0].toStdString(), names[1]);  // the first coordinates after t
  QChart* chart = browser.trajectory_chart();
  ASSERT_EQ(chart->series().size(), 3);
  for (QAbstractSeries* s : chart->series()) {
    auto* line = qobject_cast<QLineSeries*>(s);
    ASSERT_NE(line, nullptr);
    EXPECT_EQ(line->count(), rows) << line->name().toStdString();
  }
  auto* line = FindSeries<QLineSeries>(chart, QString::fromStdString(names[1]));
  ASSERT_NE(line, nullptr);
  for (int r = 0; r < rows; ++r) EXPECT_EQ(line->at(r).y(), first[static_cast<std::size_t>(r)]);

  // Choosing other columns charts those.
  const QString last = QString::fromStdString(names.back());
  browser.SetTrajectoryColumns({last});
  ASSERT_EQ(browser.trajectory_chart()->series().size(), 1);
  EXPECT_EQ(browser.trajectory_chart()->series()[0]->name(), last);

  // A file that is not a trajectory: a clear error naming it, the chart kept.
  const QString bad = TempPath("not-a-trajectory.csv");
  WriteFileAtomically(bad.toStdString(), "x,y\n1,2\n");
  EXPECT_FALSE(browser.ShowTrajectory(bad, &error));
  EXPECT_TRUE(error.contains(bad)) << error.toStdString();
  EXPECT_EQ(browser.trajectory_columns(), QStringList{last});
}

TEST(ResultsBrowserTest, AFileThatIsNotAGesimDatabaseGivesAClearError) {
  EnsureApplication();
  ResultsBrowser browser;
  QString error;
  const QString text = TempPath("notes.db");
  WriteFileAtomically(text.toStdString(), std::string(2048, 'x'));
  EXPECT_FALSE(browser.OpenDatabase(text, &error));
  EXPECT_TRUE(error.contains(text)) << error.toStdString();
  EXPECT_TRUE(error.contains("not a SQLite database")) << error.toStdString();

  const QString other = TempPath("other-program.db");
  {
    store::SqliteConnection db(other.toStdString(), store::kDefaultBusyTimeout);
    db.Execute("CREATE TABLE notes (text TEXT)", "making another program's database");
  }
  EXPECT_FALSE(browser.OpenDatabase(other, &error));
  EXPECT_TRUE(error.contains("not a gesim results database")) << error.toStdString();

  const QString missing = TempPath("missing.db");
  EXPECT_FALSE(browser.OpenDatabase(missing, &error));
  EXPECT_TRUE(error.contains("no such database")) << error.toStdString();
  EXPECT_FALSE(QFileInfo::exists(missing));  // browsing creates nothing
  EXPECT_TRUE(browser.database_path().isEmpty());

  // A good database afterwards opens, and an error later keeps what is shown.
  ASSERT_TRUE(browser.OpenDatabase(TestDatabase(), &error)) << error.toStdString();
  EXPECT_FALSE(browser.OpenDatabase(text, &error));
  EXPECT_EQ(browser.database_path(), TestDatabase());
  EXPECT_EQ(browser.table(Table::kRuns)->rowCount(), 5);
}

TEST(ResultsBrowserTest, BrowsingLeavesTheDatabaseUnchanged) {
  EnsureApplication();
  const QString copy = TempPath("copy.db");
  QFile::remove(copy);
  const std::string bytes = ReadFile(TestDatabase().toStdString());
  WriteFileAtomically(copy.toStdString(), bytes);
  {
    ResultsBrowser browser;
    QString error;
    ASSERT_TRUE(browser.OpenDatabase(copy, &error)) << error.toStdString();
    browser.Refresh();
    ASSERT_TRUE(browser.SelectRun(browser.table(Table::kRuns)->rows()[0][0].toLongLong()));
  }
  EXPECT_EQ(ReadFile(copy.toStdString()), bytes);
}

TEST(ResultsBrowserTest, MainWindowShowsResultsOfARun) {
  EnsureApplication();
  int rows = 0;
  std::vector<std::string> names;
  std::vector<double> first;
  const QString trajectory = SliderCrankTrajectory(&rows, &names, &first);
  MainWindow window;
  window.ShowResults(TestDatabase(), QFileInfo(trajectory).absolutePath());
  ResultsBrowser* browser = window.results_browser();
  ASSERT_NE(browser, nullptr);
  EXPECT_EQ(browser->database_path(), TestDatabase());
  EXPECT_EQ(browser->table(Table::kRuns)->rowCount(), 5);
  ASSERT_EQ(browser->trajectory_chart()->series().size(), 3);
  EXPECT_EQ(qobject_cast<QLineSeries*>(browser->trajectory_chart()->series()[0])->count(), rows);
  EXPECT_TRUE(browser->isVisibleTo(&window));

  // A run that wrote no trajectory (a synthetic scenario) does not keep the last one shown.
  const QString no_trajectory = TempPath("scenario-out");
  QDir().mkpath(no_trajectory);
  window.ShowResults(TestDatabase(), no_trajectory);
  EXPECT_TRUE(browser->trajectory_chart()->series().isEmpty());
  EXPECT_TRUE(browser->trajectory_column_names().isEmpty());
  EXPECT_EQ(browser->table(Table::kRuns)->rowCount(), 5);
}

}  // namespace
}  // namespace gesim::studio
