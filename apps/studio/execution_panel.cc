#include "execution_panel.h"

#include <QAction>
#include <QCheckBox>
#include <QComboBox>
#include <QDateTime>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMetaObject>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QTimer>
#include <QToolButton>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <exception>

#include "gesim/core/diagnostic.h"
#include "gesim/exec/backend_choice.h"
#include "gesim/exec/configuration.h"
#include "gesim/model/model_writer.h"
#include "gesim/run/model_check_sequence.h"
#include "gesim/run/settings_override.h"
#include "scripts_form.h"

namespace gesim::studio {

namespace {

// "12.3 s", "4:05", "1:02:03".
QString Duration(double seconds) {
  if (seconds < 60.0) return QStringLiteral("%1 s").arg(seconds, 0, 'f', 1);
  const auto total = static_cast<qint64>(seconds + 0.5);
  const qint64 h = total / 3600, m = total / 60 % 60, s = total % 60;
  const QString ms =
      QStringLiteral("%1:%2").arg(m, h > 0 ? 2 : 1, 10, QChar('0')).arg(s, 2, 10, QChar('0'));
  return h > 0 ? QStringLiteral("%1:%2").arg(h).arg(ms) : ms;
}

}  // namespace

ExecutionPanel::ExecutionPanel(QWidget* parent)
    : QWidget(parent),
      mode_(new QComboBox),
      threads_(new QLineEdit),
      backend_(new QLineEdit),
      on_failure_(new QComboBox),
      overrides_(new QPlainTextEdit),
      gpus_(new QSpinBox),
      gpu_interface_(new QComboBox),
      allow_oversubscription_(new QCheckBox(tr("allow oversubscription"))),
      allow_foreign_(new QCheckBox(tr("allow foreign samples"))),
      allow_large_(new QCheckBox(tr("allow large"))),
      run_(new QToolButton),
      cancel_(new QPushButton(tr("Cancel"))),
      progress_(new QProgressBar),
      elapsed_(new QLabel),
      remaining_(new QLabel),
      log_(new QPlainTextEdit),
      timer_(new QTimer(this)) {
  setObjectName("executionPanel");
  mode_->setObjectName("executionMode");
  mode_->addItem(tr("config's mode"), QString());
  for (const run::Mode m : run::AllModes()) {
    mode_->addItem(QString::fromLatin1(run::ModeName(m)), QString::fromLatin1(run::ModeName(m)));
  }
  mode_->setToolTip(tr("The execution mode (docs/tuning.md); by default the model's config mode"));
  run_->setObjectName("executionRun");
  run_->setText(tr("Run"));
  cancel_->setObjectName("executionCancel");
  cancel_->setEnabled(false);
  progress_->setObjectName("executionProgress");
  progress_->setRange(0, 1);
  progress_->setValue(0);
  progress_->setFormat(QStringLiteral("%v / %m"));
  elapsed_->setObjectName("executionElapsed");
  remaining_->setObjectName("executionRemaining");
  elapsed_->setText(tr("elapsed: -"));
  remaining_->setText(tr("remaining: -"));
  log_->setObjectName("executionLog");
  log_->setReadOnly(true);
  log_->setLineWrapMode(QPlainTextEdit::NoWrap);

  threads_->setObjectName("executionThreads");
  threads_->setPlaceholderText(tr("config's"));
  threads_->setToolTip(
      tr("E x I threads (gesim run --threads): one pair for a simple run (2x1), the pairs to try "
         "for a sweep (1x1, 2x1); empty: the model's config and scripts"));
  threads_->setMaximumWidth(110);
  backend_->setObjectName("executionBackend");
  backend_->setPlaceholderText(tr("config's"));
  backend_->setToolTip(
      tr("Backends (gesim run --backend), separated by ';': dense-lapack; "
         "terminal=dense-blis,structural=dense-small; empty: the model's"));
  backend_->setMaximumWidth(220);
  on_failure_->setObjectName("executionOnFailure");
  on_failure_->addItem(tr("model's onFailure"), QString());
  on_failure_->addItem(tr("stop"), QStringLiteral("stop"));
  on_failure_->addItem(tr("continue"), QStringLiteral("continue"));
  on_failure_->setToolTip(tr("When a step fails (gesim run --on-failure)"));
  overrides_->setObjectName("executionOverrides");
  overrides_->setPlaceholderText(tr("set KEY=VALUE, one a line: tEnd=2, L1=0.3"));
  overrides_->setToolTip(
      tr("Overrides (gesim run --set), one KEY=VALUE a line: a setting (tEnd, tIncr, the "
         "tolerances, maxIterations, onFailure, trajectory) or a parameter of the model; for "
         "this run only, the document is not changed"));
  overrides_->setMaximumHeight(3 * overrides_->fontMetrics().lineSpacing() + 12);
  gpus_->setObjectName("executionGpus");
  gpus_->setRange(-1, 1024);
  gpus_->setMinimumWidth(90);
  gpus_->setValue(-1);
  gpus_->setSpecialValueText(tr("config's"));  // shown at -1
  gpus_->setToolTip(tr("GPUs of a simple run (gesim run --gpus); config's: the model's config"));
  gpu_interface_->setObjectName("executionGpuInterface");
  gpu_interface_->addItem(tr("config's interface"), QString());
  for (const exec::GpuInterface i : {exec::GpuInterface::kDevice, exec::GpuInterface::kHostSolve}) {
    gpu_interface_->addItem(QString::fromLatin1(exec::ToString(i)),
                            QString::fromLatin1(exec::ToString(i)));
  }
  gpu_interface_->setToolTip(
      tr("A simple run with GPUs (gesim run --gpu-interface): device keeps the data on the GPU, "
         "host-solve solves on the CPU"));
  allow_oversubscription_->setObjectName("executionAllowOversubscription");
  allow_oversubscription_->setToolTip(
      tr("Let E x I exceed the logical cores (gesim run --allow-oversubscription)"));
  allow_foreign_->setObjectName("executionAllowForeign");
  allow_foreign_->setToolTip(
      tr("Autotuning: use training samples of other machines when this one has none (gesim run "
         "--allow-foreign)"));
  allow_large_->setObjectName("executionAllowLarge");
  allow_large_->setToolTip(
      tr("Run even when the estimate of the run's memory exceeds this machine's (gesim run "
         "--allow-large)"));

  auto* controls = new QHBoxLayout;
  controls->addWidget(new QLabel(tr("Mode:")));
  controls->addWidget(mode_);
  controls->addWidget(new QLabel(tr("E x I:")));
  controls->addWidget(threads_);
  controls->addWidget(new QLabel(tr("Backend:")));
  controls->addWidget(backend_);
  controls->addWidget(on_failure_);
  controls->addWidget(run_);
  controls->addWidget(cancel_);
  controls->addWidget(progress_, 1);
  controls->addWidget(elapsed_);
  controls->addWidget(remaining_);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addLayout(controls);
  auto* machine_row = new QHBoxLayout;
  machine_row->addWidget(new QLabel(tr("GPUs:")));
  machine_row->addWidget(gpus_);
  machine_row->addWidget(gpu_interface_);
  machine_row->addWidget(allow_oversubscription_);
  machine_row->addWidget(allow_foreign_);
  machine_row->addWidget(allow_large_);
  machine_row->addStretch(1);
  layout->addLayout(machine_row);
  option_widgets_ = {threads_,
                     backend_,
                     on_failure_,
                     overrides_,
                     gpus_,
                     gpu_interface_,
                     allow_oversubscription_,
                     allow_foreign_,
                     allow_large_};
  auto* set_row = new QHBoxLayout;
  set_row->addWidget(new QLabel(tr("Set:")), 0, Qt::AlignTop);
  set_row->addWidget(overrides_, 1);
  layout->addLayout(set_row);
  layout->addWidget(log_, 1);

  timer_->setInterval(100);
  connect(timer_, &QTimer::timeout, this, &ExecutionPanel::Poll);
  connect(cancel_, &QPushButton::clicked, this, &ExecutionPanel::Cancel);
}

// The worker's destructor (a member) cancels and joins; nothing else may run after the widgets
// are gone, so stop the timer first.
ExecutionPanel::~ExecutionPanel() { timer_->stop(); }

void ExecutionPanel::SetRunAction(QAction* action) { run_->setDefaultAction(action); }

bool ExecutionPanel::Options(RunOptions* options, QString* error) const {
  *options = {};
  const QString threads = threads_->text().trimmed();
  if (!threads.isEmpty()) {
    const auto pairs = ParseThreadPairs(threads);
    if (!pairs) {
      if (error) {
        *error = tr("threads: '%1' is not a list of E x I pairs (each at least 1), e.g. 2x1 or "
                    "1x1, 2x1")
                     .arg(threads);
      }
      return false;
    }
    options->threads = *pairs;
  }
  if (!backend_->text().trimmed().isEmpty()) options->backends = ParseBackends(backend_->text());
  const QString on_failure = on_failure_->currentData().toString();
  if (!on_failure.isEmpty()) options->stop_on_failure = on_failure == QLatin1String("stop");
  if (gpus_->value() >= 0) options->gpus = gpus_->value();
  const QString interface = gpu_interface_->currentData().toString();
  if (!interface.isEmpty()) {
    exec::GpuInterface chosen = exec::GpuInterface::kDevice;
    if (exec::ParseGpuInterface(interface.toStdString(), &chosen)) options->gpu_interface = chosen;
  }
  options->allow_oversubscription = allow_oversubscription_->isChecked();
  options->allow_foreign = allow_foreign_->isChecked();
  options->allow_large = allow_large_->isChecked();
  // Each line KEY=VALUE (blank lines skipped); VALUE a number where it reads as one, else a
  // word. The library checks the key and the value and words the refusal.
  const QStringList lines = overrides_->toPlainText().split('\n');
  for (int i = 0; i < lines.size(); ++i) {
    const QString line = lines[i].trimmed();
    if (line.isEmpty()) continue;
    const qsizetype equals = line.indexOf('=');
    const QString key = equals < 0 ? QString() : line.left(equals).trimmed();
    const QString text = equals < 0 ? QString() : line.mid(equals + 1).trimmed();
    if (key.isEmpty() || text.isEmpty()) {
      if (error)
        *error = tr("set, line %1: '%2' is not KEY=VALUE, e.g. tEnd=2").arg(i + 1).arg(line);
      return false;
    }
    bool is_number = false;
    const double number = text.toDouble(&is_number);
    run::SettingValue value = text.toStdString();
    if (is_number && std::isfinite(number)) value = number;
    try {
      run::AddOverride(options->overrides, key.toStdString(), value);
    } catch (const std::exception& e) {
      if (error) *error = tr("set %1").arg(QString::fromStdString(e.what()));
      return false;
    }
  }
  return true;
}

QString ExecutionPanel::mode() const { return mode_->currentData().toString(); }

void ExecutionPanel::set_mode(const QString& mode) {
  const int index = mode_->findData(mode);
  if (index >= 0) mode_->setCurrentIndex(index);
}

bool ExecutionPanel::Start(const model::Model& model, const QString& file) {
  if (running()) {
    AppendLine(tr("a run is going already; cancel it first"));
    return false;
  }
  RunOptions options;
  QString error;
  if (!Options(&options, &error)) {
    AppendLine(tr("error: %1").arg(error));
    return false;
  }
  model::Model run_model = model;
  run::RunPlan plan;
  try {
    if (!options.overrides.settings.empty() || !options.overrides.parameters.empty()) {
      // As gesim run --set does it: the model's text read again with the parameter values
      // replaced (their expressions follow), the settings applied, then the full check.
      const std::string path = file.toStdString();
      const run::CheckedModel checked = run::CheckModelText(
          model::WriteModelText(model), path, run::OverrideCheckOptions(options.overrides, path));
      if (!checked.coherent()) {
        for (const Diagnostic& d : checked.diagnostics) {
          if (d.severity == Diagnostic::Severity::kError) {
            AppendLine(tr("set: %1").arg(QString::fromStdString(d.Format(path))));
          }
        }
        AppendLine(tr("error: the model with these overrides is not coherent; nothing ran"));
        return false;
      }
      run_model = checked.model;
    }
    if (options.stop_on_failure) run_model.settings.stop_on_failure = *options.stop_on_failure;
    // Backend texts are checked as gesim run checks them, before anything runs.
    for (const std::string& text : options.backends) exec::BackendChoice::Parse({text});
    plan = PlanRun(run_model, file.toStdString(), mode().toStdString(), options);
  } catch (const std::exception& e) {
    AppendLine(tr("error: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  plan_database_ = QString::fromStdString(plan.database);
  plan_out_dir_ = QString::fromStdString(plan.out_dir);
  AppendLine(tr("--- %1: run started").arg(QDateTime::currentDateTime().toString(Qt::ISODate)));
  // The worker wakes the panel from its thread with a queued call: the panel outlives the
  // thread (its member worker_ joins it), and Qt drops calls queued to a deleted object.
  if (!worker_.Start(run_model, file.toStdString(), plan, [this] {
        QMetaObject::invokeMethod(this, &ExecutionPanel::Poll, Qt::QueuedConnection);
      })) {
    return false;
  }
  running_ = true;
  clock_.start();
  progress_->setRange(0, 0);  // busy until the plan is known
  elapsed_->setText(tr("elapsed: 0.0 s"));
  remaining_->setText(tr("remaining: -"));
  cancel_->setEnabled(true);
  mode_->setEnabled(false);
  for (QWidget* w : option_widgets_) {
    w->setEnabled(false);
  }
  timer_->start();
  emit RunningChanged(true);
  return true;
}

void ExecutionPanel::Cancel() {
  if (!running()) return;
  worker_.Cancel();
  AppendLine(tr("cancel requested"));
  cancel_->setEnabled(false);
}

QString ExecutionPanel::LogText() const { return log_->toPlainText(); }

void ExecutionPanel::AppendLine(const QString& line) { log_->appendPlainText(line); }

void ExecutionPanel::Poll() {
  if (!running_) return;
  RunWorker::Snapshot s = worker_.Poll();
  for (const auto& line : s.new_lines) AppendLine(QString::fromStdString(line));
  const double elapsed = static_cast<double>(clock_.elapsed()) / 1000.0;
  elapsed_->setText(tr("elapsed: %1").arg(Duration(elapsed)));
  if (s.planned > 0) {
    progress_->setRange(0, s.planned);
    progress_->setValue(std::min(s.done, s.planned));
    if (s.done > 0 && s.done < s.planned) {
      remaining_->setText(
          tr("remaining: %1").arg(Duration(elapsed * (s.planned - s.done) / s.done)));
    } else if (s.done >= s.planned) {
      remaining_->setText(tr("remaining: 0.0 s"));
    }
  }
  if (!s.finished) return;
  running_ = false;
  timer_->stop();
  if (progress_->maximum() == 0) progress_->setRange(0, 1);  // never learned its plan
  last_ok_ = s.ok;
  last_cancelled_ = s.cancelled;
  AppendLine(s.cancelled ? tr("--- cancelled after %1").arg(Duration(elapsed))
             : s.ok      ? tr("--- finished in %1").arg(Duration(elapsed))
                         : tr("--- failed after %1").arg(Duration(elapsed)));
  cancel_->setEnabled(false);
  mode_->setEnabled(true);
  for (QWidget* w : option_widgets_) {
    w->setEnabled(true);
  }
  emit RunningChanged(false);
  // A run that failed before anything was stored leaves no database to open.
  emit RunFinished(QFileInfo::exists(plan_database_) ? plan_database_ : QString(), plan_out_dir_);
}

}  // namespace gesim::studio
