#include "execution_panel.h"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include <QAction>
#include <QChart>
#include <QCheckBox>
#include <QComboBox>
#include <QCoreApplication>
#include <QDir>
#include <QEventLoop>
#include <QFile>
#include <QFileInfo>
#include <QLabel>
#include <QLineEdit>
#include <QLineSeries>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QScatterSeries>
#include <QSpinBox>
#include <QTimer>
#include <chrono>
#include <functional>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <variant>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/core/machine.h"
#include "gesim/exec/configuration.h"
#include "gesim/exec/devices.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_reader.h"
#include "gesim/store/database.h"
#include "gesim/synthetic/synthetic_system.h"
#include "gesim/tuning/machine_fingerprint.h"
#include "main_window.h"
#include "results_browser.h"
#include "results_table_model.h"
#include "studio_test_app.h"
#include "timing_chart.h"

namespace gesim::studio {
namespace {

using Clock = std::chrono::steady_clock;

// T and one structural group of `dim`, `steps` steps: microseconds per step.
model::Model SmallScenario(int steps, int dim = 6) {
  synthetic::ScenarioParameters p;
  p.scenario.num_sg = 1;
  p.scenario.dim_t = dim;
  p.scenario.dim_sg = dim;
  p.scenario.sparsity = 50;
  p.t_incr = 0.001;
  p.t_end = 0.001 * steps;
  p.name = "small";
  model::Model m = synthetic::MakeScenarioModel(p);
  m.scripts.max_threads = 1;
  m.scripts.threads = {{1, 1}};
  m.scripts.backends = {"dense-small"};
  return m;
}

// A window holding `m`, saved as `name` in a fresh folder (the database and out folder go
// beside it).
void OpenSaved(MainWindow* window, const model::Model& m, const QString& name) {
  const QString path = TempPath(name);
  ASSERT_TRUE(QDir().mkpath(QFileInfo(path).path()));
  // No dialog may ever block a test.
  window->set_save_path_question([] { return QString(); });
  window->document()->Reset(m, true);
  ASSERT_TRUE(window->SaveAs(path));
  ASSERT_TRUE(window->last_check().coherent());
}

template <typename Series>
Series* FindSeries(QChart* chart, const QString& name) {
  for (QAbstractSeries* s : chart->series()) {
    if (s->name() == name) return qobject_cast<Series*>(s);
  }
  return nullptr;
}

// Spins the event loop until RunFinished (true) or `timeout_ms` (false).
bool WaitForFinished(ExecutionPanel* panel, int timeout_ms) {
  if (!panel->running()) return true;
  QEventLoop loop;
  bool finished = false;
  QObject::connect(panel, &ExecutionPanel::RunFinished, &loop, [&] {
    finished = true;
    loop.quit();
  });
  QTimer::singleShot(timeout_ms, &loop, &QEventLoop::quit);
  loop.exec();
  return finished;
}

// Spins the event loop until `ready()` or `timeout_ms`.
bool WaitUntil(const std::function<bool()>& ready, int timeout_ms) {
  const auto end = Clock::now() + std::chrono::milliseconds(timeout_ms);
  while (!ready()) {
    if (Clock::now() > end) return false;
    QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::vector<store::RunRecord> StoredRuns(const QString& path) {
  store::Database db = store::Database::Open(path.toStdString(), tuning::ThisMachineFingerprint());
  return db.Runs({});
}

std::string IntegrityCheck(const QString& path) {
  sqlite3* db = nullptr;
  std::string result = "cannot open";
  if (sqlite3_open_v2(path.toStdString().c_str(), &db, SQLITE_OPEN_READONLY, nullptr) ==
      SQLITE_OK) {
    sqlite3_stmt* statement = nullptr;
    if (sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &statement, nullptr) == SQLITE_OK &&
        sqlite3_step(statement) == SQLITE_ROW) {
      result = reinterpret_cast<const char*>(sqlite3_column_text(statement, 0));
    }
    sqlite3_finalize(statement);
  }
  sqlite3_close(db);
  return result;
}

TEST(ExecutionPanel, ASimpleScenarioRunFromTheWindowIsStoredWithItsLogAndFullProgress) {
  EnsureApplication();
  MainWindow window;
  ASSERT_NO_FATAL_FAILURE(OpenSaved(&window, SmallScenario(40), "exec-simple/small.yaml"));
  ExecutionPanel* panel = window.execution();
  panel->set_mode("simple");
  ASSERT_TRUE(window.Execute());
  EXPECT_TRUE(panel->running());
  EXPECT_FALSE(window.execute_action()->isEnabled());  // one run at a time
  EXPECT_TRUE(panel->cancel_button()->isEnabled());
  ASSERT_TRUE(WaitForFinished(panel, 60000)) << panel->LogText().toStdString();
  EXPECT_TRUE(panel->last_ok()) << panel->LogText().toStdString();
  EXPECT_FALSE(panel->last_cancelled());
  EXPECT_TRUE(window.execute_action()->isEnabled());
  EXPECT_FALSE(panel->cancel_button()->isEnabled());

  const QString database = QFileInfo(window.document()->path()).dir().filePath("gesim.db");
  EXPECT_EQ(panel->last_database(), database);
  ASSERT_TRUE(QFileInfo::exists(database));
  const auto runs = StoredRuns(database);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].key.mode, "simple");
  EXPECT_EQ(runs[0].steps, 40);
  EXPECT_TRUE(QFileInfo::exists(QDir(panel->last_out_dir()).filePath("summary.json")));

  EXPECT_TRUE(panel->elapsed_label()->text().startsWith("elapsed: "));
  EXPECT_NE(panel->elapsed_label()->text(), "elapsed: -");
  EXPECT_EQ(panel->remaining_label()->text(), "remaining: 0.0 s");
  EXPECT_EQ(panel->progress_bar()->maximum(), 40);
  EXPECT_EQ(panel->progress_bar()->value(), 40);
  const QStringList lines = panel->LogText().split('\n');
  EXPECT_GE(lines.size(), 5);
  EXPECT_TRUE(panel->LogText().contains("simple [40/40]"));
  EXPECT_TRUE(panel->LogText().contains("stored in"));

  // The finished run opens in the results browser: its one run, and the timing chart's point
  // for its one configuration at the stored wall time.
  ResultsBrowser* results = window.results_browser();
  EXPECT_EQ(results->database_path(), database);
  EXPECT_EQ(results->table(ResultsBrowser::Table::kRuns)->rowCount(), 1);
  auto* mean = FindSeries<QScatterSeries>(results->timing_chart(), kMeanSeriesName);
  ASSERT_NE(mean, nullptr);
  ASSERT_EQ(mean->count(), 1);
  EXPECT_DOUBLE_EQ(mean->at(0).y(), runs[0].wall_seconds);
}

TEST(ExecutionPanel, CancelStopsALongSweepWithinASecondKeepingOnlyCompleteRuns) {
  EnsureApplication();
  MainWindow window;
  model::Model m = SmallScenario(50);
  m.config.repetitions = 100000;  // far more runs than the test waits for
  ASSERT_NO_FATAL_FAILURE(OpenSaved(&window, m, "exec-cancel/small.yaml"));
  ExecutionPanel* panel = window.execution();
  panel->set_mode("normal");
  ASSERT_TRUE(window.Execute());
  // Begun: a few runs are stored.
  ASSERT_TRUE(WaitUntil([&] { return panel->progress_bar()->value() >= 3; }, 60000))
      << panel->LogText().toStdString();
  // An edit while running does not reach the run (the worker has its copy).
  model::Model edited = window.document()->model();
  edited.scenario->dim_sg = 40;
  window.document()->Edit(edited, "bigger");
  EXPECT_FALSE(window.execute_action()->isEnabled());  // the check after the edit keeps it off

  const auto cancelled_at = Clock::now();
  panel->cancel_button()->click();
  ASSERT_TRUE(WaitForFinished(panel, 10000));
  const double seconds = std::chrono::duration<double>(Clock::now() - cancelled_at).count();
  EXPECT_LT(seconds, 1.0);  // the bound
  EXPECT_TRUE(panel->last_cancelled());
  EXPECT_TRUE(panel->LogText().contains("cancelled"));
  EXPECT_FALSE(panel->running());

  const QString database = panel->last_database();
  EXPECT_EQ(IntegrityCheck(database), "ok");
  const auto runs = StoredRuns(database);
  ASSERT_GE(runs.size(), 3u);
  EXPECT_LT(runs.size(), 100000u);
  for (const auto& r : runs) {
    EXPECT_TRUE(r.ok) << r.failure;
    EXPECT_EQ(r.steps, 50);  // complete: every step, not the cancelled part
    // Its timing rows: both groups, every routine called once per step at least.
    std::set<std::string> groups;
    for (const auto& g : r.groups) {
      groups.insert(g.group);
      EXPECT_GE(g.calls, 50) << g.group << " " << g.routine;
      EXPECT_EQ(g.size, 6) << "the edit made while running reached the run";
    }
    EXPECT_EQ(groups, (std::set<std::string>{"T", "SG1"}));
  }

  // Running again works: the edited model (saved), in simple mode, to the end.
  ASSERT_TRUE(window.Save());
  panel->set_mode("simple");
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(panel, 60000));
  EXPECT_TRUE(panel->last_ok()) << panel->LogText().toStdString();
  EXPECT_EQ(StoredRuns(database).size(), runs.size() + 1);
  // The log keeps both runs.
  EXPECT_EQ(panel->LogText().count("run started"), 2);
}

TEST(ExecutionPanel, ClosingTheWindowDuringARunCancelsAndJoinsTheWorker) {
  EnsureApplication();
  QString database;
  {
    MainWindow window;
    model::Model m = SmallScenario(50);
    m.config.repetitions = 100000;
    ASSERT_NO_FATAL_FAILURE(OpenSaved(&window, m, "exec-close/small.yaml"));
    window.execution()->set_mode("normal");
    ASSERT_TRUE(window.Execute());
    ASSERT_TRUE(WaitUntil([&] { return window.execution()->progress_bar()->value() >= 1; }, 60000));
    database = window.execution()->last_database();
  }  // the panel's destructor cancels and joins: no thread is left writing the database
  EXPECT_EQ(IntegrityCheck(database), "ok");
  const std::size_t runs = StoredRuns(database).size();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  EXPECT_EQ(StoredRuns(database).size(), runs);  // nothing is still running
}

TEST(ExecutionPanel, ASliderCrankRunWritesItsTrajectoryInTheOutFolder) {
  EnsureApplication();
  MainWindow window;
  model::Model m = mechanisms::MakeMechanism("slider-crank");
  m.settings.t_incr = 0.01;
  m.settings.t_end = 0.2;
  ASSERT_NO_FATAL_FAILURE(OpenSaved(&window, m, "exec-mechanism/slider-crank.yaml"));
  window.execution()->set_mode("simple");
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(window.execution(), 60000));
  EXPECT_TRUE(window.execution()->last_ok()) << window.execution()->LogText().toStdString();
  const QString csv = QDir(window.execution()->last_out_dir()).filePath("trajectory.csv");
  QFile file(csv);
  ASSERT_TRUE(file.open(QIODevice::ReadOnly)) << csv.toStdString();
  const QStringList rows = QString::fromUtf8(file.readAll()).trimmed().split('\n');
  EXPECT_EQ(rows.size(), 1 + 1 + 20);  // the header, t = 0 and 20 steps
  EXPECT_TRUE(rows[0].startsWith("t"));
  EXPECT_EQ(window.execution()->progress_bar()->value(), 20);
  // ... and the results browser charts it: a line per coordinate shown, a point per row.
  QChart* chart = window.results_browser()->trajectory_chart();
  ASSERT_FALSE(chart->series().isEmpty());
  for (QAbstractSeries* s : chart->series()) {
    auto* line = qobject_cast<QLineSeries*>(s);
    ASSERT_NE(line, nullptr);
    EXPECT_EQ(line->count(), 1 + 20) << line->name().toStdString();
  }
}

TEST(ExecutionPanel, ANeverSavedModelIsSavedFirstAndCancellingTheQuestionRunsNothing) {
  EnsureApplication();
  MainWindow window;
  window.set_save_path_question([] { return QString(); });
  window.document()->Reset(SmallScenario(5), true);
  EXPECT_FALSE(window.Execute());
  EXPECT_FALSE(window.execution()->running());
  const QString path = TempPath("exec-unsaved/small.yaml");
  ASSERT_TRUE(QDir().mkpath(QFileInfo(path).path()));
  window.set_save_path_question([path] { return path; });
  window.execution()->set_mode("simple");
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(window.execution(), 60000));
  EXPECT_EQ(window.document()->path(), path);
  EXPECT_TRUE(window.execution()->last_ok());
}

TEST(ExecutionPanel, TrainingThenAutotuningStoreSamplesAndThePredictedRun) {
  EnsureApplication();
  MainWindow window;
  model::Model m = SmallScenario(10);
  m.config.repetitions = 1;
  ASSERT_NO_FATAL_FAILURE(OpenSaved(&window, m, "exec-tuning/small.yaml"));
  ExecutionPanel* panel = window.execution();
  panel->set_mode("training");
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(panel, 120000));
  ASSERT_TRUE(panel->last_ok()) << panel->LogText().toStdString();
  EXPECT_EQ(panel->progress_bar()->value(), panel->progress_bar()->maximum());
  panel->set_mode("autotuning");
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(panel, 120000));
  ASSERT_TRUE(panel->last_ok()) << panel->LogText().toStdString();
  EXPECT_TRUE(panel->LogText().contains("autotuning: E=1 I=1 dense-small: predicted"));
  const auto runs = StoredRuns(panel->last_database());
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].key.mode, "autotuning");
  EXPECT_EQ(runs[0].steps, 10);
}

TEST(ExecutionPanel, AnErrorEndsTheRunWithItsMessageInTheLogAndExecuteWorksAgain) {
  EnsureApplication();
  MainWindow window;
  model::Model m = SmallScenario(5);
  m.config.backend = "nosuchgroup=dense-small";  // coherent, but no group of that name
  ASSERT_NO_FATAL_FAILURE(OpenSaved(&window, m, "exec-error/small.yaml"));
  ExecutionPanel* panel = window.execution();
  panel->set_mode("simple");
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(panel, 60000));
  EXPECT_FALSE(panel->last_ok());
  EXPECT_FALSE(panel->last_cancelled());
  EXPECT_TRUE(panel->LogText().contains("simple: error: "));
  EXPECT_TRUE(panel->LogText().contains("nosuchgroup")) << panel->LogText().toStdString();
  // The library's message names the quantity; the studio has no --backend option to point at.
  EXPECT_TRUE(panel->LogText().contains("backend choice: ")) << panel->LogText().toStdString();
  EXPECT_FALSE(panel->LogText().contains("--backend")) << panel->LogText().toStdString();
  EXPECT_TRUE(panel->LogText().contains("--- failed after"));
  EXPECT_TRUE(window.execute_action()->isEnabled());
  EXPECT_FALSE(QFileInfo::exists(panel->last_database()));  // nothing ran, nothing stored
}

TEST(ExecutionPanel, PlanRunFollowsTheCliRules) {
  model::Model m = SmallScenario(5);
  m.name = "tiny";
  run::RunPlan plan = PlanRun(m, "/models/tiny.yaml", "");
  EXPECT_EQ(plan.mode, run::Mode::kSimple);  // no config mode
  EXPECT_EQ(plan.database, "/models/gesim.db");
  EXPECT_EQ(plan.out_dir, "/models/out/tiny");
  m.config.mode = "training";
  m.config.database = "results/t.db";
  plan = PlanRun(m, "/models/tiny.yaml", "");
  EXPECT_EQ(plan.mode, run::Mode::kTraining);
  EXPECT_EQ(plan.database, "/models/results/t.db");
  EXPECT_EQ(PlanRun(m, "/models/tiny.yaml", "autotuning").mode, run::Mode::kAutotuning);
  m.config.database = "/abs/x.db";
  EXPECT_EQ(PlanRun(m, "/models/tiny.yaml", "").database, "/abs/x.db");
  EXPECT_THROW(PlanRun(m, "/models/tiny.yaml", "fast"), ArgumentError);
}

TEST(ExecutionPanel, RunOptionsChooseTheConfigurationAsGesimRunsOptionsDo) {
  EnsureApplication();
  MainWindow window;
  ASSERT_NO_FATAL_FAILURE(OpenSaved(&window, SmallScenario(5), "exec-options/small.yaml"));
  ExecutionPanel* panel = window.execution();
  panel->set_mode("simple");
  panel->threads_field()->setText("2x1");
  panel->backend_field()->setText("dense-lapack");
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(panel, 60000));
  EXPECT_TRUE(panel->last_ok()) << panel->LogText().toStdString();
  EXPECT_TRUE(panel->LogText().contains("simple: E=2 I=1 dense-lapack"))
      << panel->LogText().toStdString();
  const auto runs = StoredRuns(panel->last_database());
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].explicit_threads, 2);
  EXPECT_EQ(runs[0].backend, "dense-lapack");

  // Text that does not read is refused before anything runs.
  panel->threads_field()->setText("two by one");
  EXPECT_FALSE(window.Execute());
  EXPECT_TRUE(panel->LogText().contains("threads: 'two by one'")) << panel->LogText().toStdString();
  panel->threads_field()->clear();
  panel->backend_field()->setText("no-such-backend");
  EXPECT_FALSE(window.Execute());
  EXPECT_TRUE(panel->LogText().contains("no-such-backend")) << panel->LogText().toStdString();
  EXPECT_FALSE(panel->running());

  // Two pairs in simple mode: the library refuses, as gesim run does.
  panel->backend_field()->clear();
  panel->threads_field()->setText("1x1, 2x1");
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(panel, 60000));
  EXPECT_FALSE(panel->last_ok());
  EXPECT_TRUE(panel->LogText().contains("simple: error: ")) << panel->LogText().toStdString();
}

TEST(ExecutionPanel, GpuAndPermissionOptionsReachThePlanAsGesimRunsFlagsDo) {
  EnsureApplication();
  ExecutionPanel panel;
  RunOptions options;
  QString error;
  ASSERT_TRUE(panel.Options(&options, &error));
  // Untouched: the config's GPUs and interface, nothing allowed.
  EXPECT_FALSE(options.gpus.has_value());
  EXPECT_FALSE(options.gpu_interface.has_value());
  EXPECT_FALSE(options.allow_oversubscription || options.allow_foreign || options.allow_large);
  panel.gpus_field()->setValue(2);
  panel.gpu_interface_chooser()->setCurrentIndex(
      panel.gpu_interface_chooser()->findData("host-solve"));
  panel.allow_oversubscription_box()->setChecked(true);
  panel.allow_foreign_box()->setChecked(true);
  panel.allow_large_box()->setChecked(true);
  ASSERT_TRUE(panel.Options(&options, &error)) << error.toStdString();
  ASSERT_TRUE(options.gpus.has_value());
  EXPECT_EQ(*options.gpus, 2);
  ASSERT_TRUE(options.gpu_interface.has_value());
  EXPECT_EQ(*options.gpu_interface, exec::GpuInterface::kHostSolve);
  // The plan carries them as run::RunChoices, as gesim run --gpus 2 --gpu-interface host-solve
  // --allow-oversubscription --allow-foreign --allow-large makes them.
  const run::RunPlan plan = PlanRun(SmallScenario(5), "/models/small.yaml", "simple", options);
  ASSERT_TRUE(plan.choices.gpus.has_value());
  EXPECT_EQ(*plan.choices.gpus, 2);
  EXPECT_EQ(plan.choices.gpu_interface, std::optional(exec::GpuInterface::kHostSolve));
  EXPECT_TRUE(plan.choices.allow_oversubscription);
  EXPECT_TRUE(plan.choices.allow_foreign);
  EXPECT_TRUE(plan.choices.allow_large);
  // "config's" again: unset.
  panel.gpus_field()->setValue(-1);
  panel.gpu_interface_chooser()->setCurrentIndex(0);
  ASSERT_TRUE(panel.Options(&options, &error));
  EXPECT_FALSE(options.gpus.has_value());
  EXPECT_FALSE(options.gpu_interface.has_value());
  EXPECT_EQ(panel.gpus_field()->text(), "config's");
}

TEST(ExecutionPanel, MoreGpusOrThreadsThanTheMachineHasAreRefusedWithTheLibrarysMessages) {
  EnsureApplication();
  const int cores = ThisMachine().logical_cores;
  if (cores <= 0 || cores + 1 > model::kMaxThreads) {
    GTEST_SKIP() << "the machine's logical cores are unknown or beyond the thread limit";
  }
  MainWindow window;
  ASSERT_NO_FATAL_FAILURE(OpenSaved(&window, SmallScenario(5), "exec-machine/small.yaml"));
  ExecutionPanel* panel = window.execution();
  panel->set_mode("simple");
  // One GPU more than the machine has (none here: the message says so).
  const int gpus = exec::GpuCount() + 1;
  panel->threads_field()->setText(QStringLiteral("%1x1").arg(gpus));
  panel->gpus_field()->setValue(gpus);
  panel->allow_oversubscription_box()->setChecked(true);  // E = gpus may exceed the cores
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(panel, 60000));
  EXPECT_FALSE(panel->last_ok());
  EXPECT_TRUE(panel->LogText().contains(QStringLiteral("%1 GPU%2 asked for, but this machine has ")
                                            .arg(gpus)
                                            .arg(gpus == 1 ? "" : "s")))
      << panel->LogText().toStdString();

  // E x I over the cores: refused unless oversubscription is allowed, then it runs.
  panel->gpus_field()->setValue(-1);
  panel->allow_oversubscription_box()->setChecked(false);
  panel->threads_field()->setText(QStringLiteral("%1x1").arg(cores + 1));
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(panel, 60000));
  EXPECT_FALSE(panel->last_ok());
  const QString refusal =
      QStringLiteral("E x I = %1 threads exceed the %2 logical cores of this machine")
          .arg(cores + 1)
          .arg(cores);
  EXPECT_TRUE(panel->LogText().contains(refusal)) << panel->LogText().toStdString();
  panel->allow_oversubscription_box()->setChecked(true);
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(panel, 60000));
  EXPECT_TRUE(panel->last_ok()) << panel->LogText().toStdString();
  const auto runs = StoredRuns(panel->last_database());
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].explicit_threads, cores + 1);
}

TEST(ExecutionPanel, OnFailureIsTheModelsUnlessChosen) {
  EnsureApplication();
  ExecutionPanel panel;
  RunOptions options;
  QString error;
  ASSERT_TRUE(panel.Options(&options, &error));
  EXPECT_FALSE(options.stop_on_failure.has_value());
  EXPECT_TRUE(options.threads.empty());
  EXPECT_TRUE(options.backends.empty());
  panel.on_failure_chooser()->setCurrentIndex(panel.on_failure_chooser()->findData("continue"));
  panel.backend_field()->setText("terminal=dense-blis,structural=dense-small; dense-lapack");
  ASSERT_TRUE(panel.Options(&options, &error));
  ASSERT_TRUE(options.stop_on_failure.has_value());
  EXPECT_FALSE(*options.stop_on_failure);
  EXPECT_EQ(options.backends, (std::vector<std::string>{
                                  "terminal=dense-blis,structural=dense-small", "dense-lapack"}));
}

TEST(ExecutionPanel, SetOverridesAreReadLineByLineAndCheckedByTheLibrary) {
  EnsureApplication();
  ExecutionPanel panel;
  RunOptions options;
  QString error;
  panel.overrides_field()->setPlainText("tEnd = 0.05\n\n  L1=0.3\nonFailure=continue\n");
  ASSERT_TRUE(panel.Options(&options, &error)) << error.toStdString();
  ASSERT_EQ(options.overrides.settings.size(), 2u);
  EXPECT_EQ(options.overrides.settings[0].first, "tEnd");
  EXPECT_EQ(std::get<double>(options.overrides.settings[0].second), 0.05);
  EXPECT_EQ(options.overrides.settings[1].first, "onFailure");
  EXPECT_EQ(std::get<std::string>(options.overrides.settings[1].second), "continue");
  EXPECT_EQ(options.overrides.parameters, (model::ParameterOverrides{{"L1", 0.3}}));

  panel.overrides_field()->setPlainText("tEnd=soon");
  EXPECT_FALSE(panel.Options(&options, &error));
  EXPECT_TRUE(error.startsWith("set tEnd")) << error.toStdString();
  EXPECT_TRUE(error.contains("number")) << error.toStdString();
  panel.overrides_field()->setPlainText("onFailure=retry");
  EXPECT_FALSE(panel.Options(&options, &error));
  EXPECT_TRUE(error.contains("retry")) << error.toStdString();
  panel.overrides_field()->setPlainText("tEnd=1\njust words");
  EXPECT_FALSE(panel.Options(&options, &error));
  EXPECT_TRUE(error.contains("line 2")) << error.toStdString();
}

TEST(ExecutionPanel, ASetOverrideAppliesToTheRunOnlyAndAnUnknownKeyRunsNothing) {
  EnsureApplication();
  MainWindow window;
  model::Model m = mechanisms::MakeMechanism("slider-crank");
  m.settings.t_incr = 0.01;
  m.settings.t_end = 0.2;
  ASSERT_NO_FATAL_FAILURE(OpenSaved(&window, m, "exec-set/slider-crank.yaml"));
  ExecutionPanel* panel = window.execution();
  panel->set_mode("simple");
  panel->overrides_field()->setPlainText("tEnd=0.1");
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(panel, 60000));
  EXPECT_TRUE(panel->last_ok()) << panel->LogText().toStdString();
  QFile file(QDir(panel->last_out_dir()).filePath("trajectory.csv"));
  ASSERT_TRUE(file.open(QIODevice::ReadOnly));
  const QStringList rows = QString::fromUtf8(file.readAll()).trimmed().split('\n');
  EXPECT_EQ(rows.size(), 1 + 1 + 10);  // the header, t = 0 and 10 steps of 0.01 to 0.1
  EXPECT_EQ(panel->progress_bar()->value(), 10);
  EXPECT_EQ(window.document()->model().settings.t_end.value, 0.2);  // the document keeps its own

  // A parameter of the model: its expressions follow (the slider's line y = e moves).
  ASSERT_NO_FATAL_FAILURE(
      OpenSaved(&window, model::LoadModel(GESIM_SOURCE_DIR "/models/slider-crank-by-hand.yaml"),
                "exec-set/by-hand.yaml"));
  panel->overrides_field()->setPlainText("e=0.05\ntEnd=0.01\ntIncr=0.005");
  ASSERT_TRUE(window.Execute());
  ASSERT_TRUE(WaitForFinished(panel, 60000));
  EXPECT_TRUE(panel->last_ok()) << panel->LogText().toStdString();
  QFile by_hand(QDir(panel->last_out_dir()).filePath("trajectory.csv"));
  ASSERT_TRUE(by_hand.open(QIODevice::ReadOnly));
  const QStringList lines = QString::fromUtf8(by_hand.readAll()).trimmed().split('\n');
  ASSERT_EQ(lines.size(), 1 + 1 + 2);
  const qsizetype cy = lines[0].trimmed().split(QLatin1Char(',')).indexOf("q:C.y");
  ASSERT_GE(cy, 0) << lines[0].toStdString();
  for (int r = 1; r < lines.size(); ++r) {
    EXPECT_NEAR(lines[r].trimmed().split(',')[cy].toDouble(), 0.05, 1e-9) << r;
  }

  // A key that is neither a setting nor a parameter of the model: the library's refusal.
  panel->overrides_field()->setPlainText("noSuchKey=1");
  EXPECT_FALSE(window.Execute());
  EXPECT_FALSE(panel->running());
  EXPECT_TRUE(panel->LogText().contains("'noSuchKey' is neither a setting"))
      << panel->LogText().toStdString();
}

}  // namespace
}  // namespace gesim::studio
