// The Design study panel of gesim-studio (issue #15, "The same from Python and the studio"): the
// variations (one NAME=FROM:TO:COUNT a line, as `gesim sweep --vary` takes them), the design
// (grid or lhs with its samples and seed), the output limits (OUTPUT=MIN:MAX, `--limit`), the
// variants' backend (`--backend`), the threads, the folder and whether each variant's results
// folder is kept (`--trajectories`); Run study runs
// run::DesignStudy on a worker thread (study_worker.h) with Cancel and a progress bar of the
// variants, then shows the study table and the study plot (output/study_plot.h: one column
// against one varied quantity, a heat map over two) and names the study.csv and study.json it
// wrote. Every check and message is the library's: run::ParseVariation, run::ParseDesign,
// DesignStudy::Prepare, run::RunStudy.
#ifndef GESIM_APPS_STUDIO_DESIGN_STUDY_PANEL_H_
#define GESIM_APPS_STUDIO_DESIGN_STUDY_PANEL_H_

#include <QImage>
#include <QString>
#include <QWidget>
#include <functional>
#include <string>

#include "gesim/model/model.h"
#include "gesim/output/study_table.h"
#include "gesim/run/design_study.h"
#include "study_worker.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QTableWidget;
class QTimer;

namespace gesim::studio {

class DesignStudyPanel : public QWidget {
  Q_OBJECT

 public:
  // The document a study starts from: its file ("" when never saved) and its model. False
  // when there is none to study.
  using Source = std::function<bool(std::string* file, model::Model* model)>;

  explicit DesignStudyPanel(QWidget* parent = nullptr);
  ~DesignStudyPanel() override;  // cancels a study still going and joins its thread

  void set_source(Source source) { source_ = std::move(source); }

  // The form as a run::StudySpec: each non-blank line of the variations through
  // run::ParseVariation, the design, and for lhs the samples and the seed. False with `error`
  // ("vary, line 2: variation 'l=0.3': ...") for a line the library refuses or no line at all;
  // each non-blank line of the limits through run::ParseOutputLimit, the backend field as one
  // choice (checked by DesignStudy::Prepare).
  bool Spec(run::StudySpec* spec, QString* error) const;
  // The folder the table goes to: the field's, relative to the model file's folder ("study"
  // when empty). False with `error` for a relative folder of a model never saved.
  bool Folder(const std::string& file, std::string* dir, QString* error) const;

  // Starts the study of the source's model; of the model `text` read from `file`. False, with
  // the reason in the status line, when one runs already, the form does not read, the library
  // refuses the study or the base model is incoherent (its errors listed).
  bool Start();
  bool Start(const std::string& file, const std::string& text);
  void Cancel();
  bool running() const { return worker_.running() || running_; }

  // The last finished study: its table (in the design's order), its CSV text (what study.csv
  // holds), the files written, and the plot of the chosen column.
  const output::StudyTable& table() const { return table_; }
  QString TableCsv() const;
  const QString& csv_path() const { return csv_path_; }
  const QString& json_path() const { return json_path_; }
  const QImage& plot_image() const { return plot_image_; }
  QString status() const;
  bool last_ok() const { return last_ok_; }
  // The plot of the chosen column as PNG (Cairo, as `gesim plot` draws it) or SVG, by the
  // suffix of `path`, at 640 x 400; written whole or not at all. False with `error` when there
  // is no plot or the file cannot be written.
  bool SavePlot(const QString& path, QString* error) const;
  // Asked for the plot's file name; "" cancels. Tests inject theirs.
  void set_plot_path_question(std::function<QString()> ask) {
    plot_path_question_ = std::move(ask);
  }
  bool last_cancelled() const { return last_cancelled_; }

  // For tests and the window.
  QPlainTextEdit* vary_field() { return vary_; }
  QPlainTextEdit* limits_field() { return limits_; }
  QLineEdit* backend_field() { return backend_; }
  QCheckBox* keep_variants_box() { return keep_variants_; }
  QComboBox* design_chooser() { return design_; }
  QSpinBox* samples_field() { return samples_; }
  QSpinBox* seed_field() { return seed_; }
  QSpinBox* threads_field() { return threads_; }
  QLineEdit* folder_field() { return folder_; }
  QPushButton* run_button() { return run_; }
  QPushButton* cancel_button() { return cancel_; }
  QProgressBar* progress_bar() { return progress_; }
  QTableWidget* table_view() { return table_view_; }
  QComboBox* column_chooser() { return column_; }

 signals:
  void RunningChanged(bool running);
  void Finished(bool ok);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void Poll();
  void ScalePlot();
  void ShowTable();
  void ShowPlot();
  void SetRunning(bool running);
  void UpdateDesignFields();

  Source source_;
  StudyWorker worker_;
  bool running_ = false;
  QPlainTextEdit* vary_;
  QPlainTextEdit* limits_;
  QLineEdit* backend_;
  QCheckBox* keep_variants_;
  QComboBox* design_;
  QSpinBox* samples_;
  QSpinBox* seed_;
  QSpinBox* threads_;
  QLineEdit* folder_;
  QPushButton* run_;
  QPushButton* cancel_;
  QProgressBar* progress_;
  QLabel* status_;
  QTableWidget* table_view_;
  QComboBox* column_;
  QLabel* plot_;
  std::function<QString()> plot_path_question_;
  QTimer* timer_;
  output::StudyTable table_;
  QString csv_path_;
  QString json_path_;
  QImage plot_image_;
  bool last_ok_ = false;
  bool last_cancelled_ = false;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_DESIGN_STUDY_PANEL_H_
