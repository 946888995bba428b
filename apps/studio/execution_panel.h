// The Execution panel of gesim-studio: the mode chooser (the model's config mode by default),
// Run (the window's Execute action) and Cancel, a progress bar (steps done of planned for a
// simple run, runs or jobs for the sweeps), the elapsed and remaining time (the remaining one
// estimated from the rate so far) and a log that keeps every line of every run of the session.
// The run itself is a RunWorker on its own thread, on a copy of the model: editing while it
// runs does not touch it, and the window never waits for it.
#ifndef GESIM_APPS_STUDIO_EXECUTION_PANEL_H_
#define GESIM_APPS_STUDIO_EXECUTION_PANEL_H_

#include <QElapsedTimer>
#include <QString>
#include <QWidget>
#include <vector>

#include "gesim/model/model.h"
#include "run_worker.h"

class QAction;
class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTimer;
class QToolButton;

namespace gesim::studio {

class ExecutionPanel : public QWidget {
  Q_OBJECT

 public:
  explicit ExecutionPanel(QWidget* parent = nullptr);
  // Cancels a run still going and waits for its thread (at most one step or one sweep run).
  ~ExecutionPanel() override;

  // The Run button triggers `action` (the window's Execute) and follows its enabled state.
  void SetRunAction(QAction* action);

  // The mode chosen: "" (the model's config mode), "simple", "normal", "training" or
  // "autotuning".
  QString mode() const;
  void set_mode(const QString& mode);  // "" or one of the four

  // Starts a run of (a copy of) `model`, whose file is `file` (the folder its relative paths
  // start from). False, with the reason in the log, when one runs already or the mode is
  // unknown.
  bool Start(const model::Model& model, const QString& file);
  void Cancel();  // asks the running run to stop (the library checks between steps or runs)
  bool running() const { return worker_.running() || running_; }

  // The run options (`gesim run`'s --threads, --backend, --on-failure, --set, --gpus,
  // --gpu-interface, --allow-oversubscription, --allow-foreign, --allow-large): E x I pairs
  // ("2x1"; several for a sweep), backends separated by ';', stop / continue, KEY=VALUE
  // overrides one a line (checked by run::AddOverride), a GPU count and interface (simple mode;
  // "config's" leaves the model's) and the three permissions. Empty fields leave the model's.
  // False with `error` for text that does not read or an override the library refuses; the
  // rest (too many GPUs, oversubscription, memory, foreign samples) the run refuses with the
  // library's message in the log.
  bool Options(RunOptions* options, QString* error) const;

  // For tests and the window.
  QComboBox* mode_chooser() { return mode_; }
  QLineEdit* threads_field() { return threads_; }
  QLineEdit* backend_field() { return backend_; }
  QComboBox* on_failure_chooser() { return on_failure_; }
  QPlainTextEdit* overrides_field() { return overrides_; }
  QSpinBox* gpus_field() { return gpus_; }  // -1: the config's
  QComboBox* gpu_interface_chooser() { return gpu_interface_; }
  QCheckBox* allow_oversubscription_box() { return allow_oversubscription_; }
  QCheckBox* allow_foreign_box() { return allow_foreign_; }
  QCheckBox* allow_large_box() { return allow_large_; }
  QPushButton* cancel_button() { return cancel_; }
  QProgressBar* progress_bar() { return progress_; }
  QPlainTextEdit* log() { return log_; }
  QLabel* elapsed_label() { return elapsed_; }
  QLabel* remaining_label() { return remaining_; }
  QString LogText() const;
  bool last_ok() const { return last_ok_; }
  bool last_cancelled() const { return last_cancelled_; }
  const QString& last_database() const { return plan_database_; }
  const QString& last_out_dir() const { return plan_out_dir_; }

 signals:
  void RunningChanged(bool running);
  // A run ended (finished, failed or cancelled): its database ("" when the run made none) and
  // its results folder.
  void RunFinished(QString database_path, QString out_dir);

 private:
  void Poll();  // the worker's progress and new lines into the widgets
  void AppendLine(const QString& line);

  RunWorker worker_;
  bool running_ = false;  // between Start and the Poll that sees the end
  QComboBox* mode_;
  QLineEdit* threads_;
  QLineEdit* backend_;
  QComboBox* on_failure_;
  QPlainTextEdit* overrides_;  // set KEY=VALUE, one a line
  QSpinBox* gpus_;
  QComboBox* gpu_interface_;
  QCheckBox* allow_oversubscription_;
  QCheckBox* allow_foreign_;
  QCheckBox* allow_large_;
  std::vector<QWidget*> option_widgets_;  // disabled while a run goes
  QToolButton* run_;
  QPushButton* cancel_;
  QProgressBar* progress_;
  QLabel* elapsed_;
  QLabel* remaining_;
  QPlainTextEdit* log_;
  QTimer* timer_;
  QElapsedTimer clock_;
  bool last_ok_ = false;
  bool last_cancelled_ = false;
  QString plan_database_;
  QString plan_out_dir_;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_EXECUTION_PANEL_H_
