#include "design_study_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDir>
#include <QEvent>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QMetaObject>
#include <QPixmap>
#include <QPlainTextEdit>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QSplitter>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <exception>
#include <thread>

#include "gesim/core/diagnostic.h"
#include "gesim/model/model_writer.h"
#include "gesim/output/cairo_plot.h"
#include "gesim/output/study_plot.h"
#include "gesim/output/svg_plot.h"
#include "gesim/run/run.h"
#include "image_file.h"

namespace gesim::studio {
namespace {

QString Number(double v) { return std::isfinite(v) ? QString::number(v, 'g', 6) : QString(); }

constexpr int kPlotWidth = 640;
constexpr int kPlotHeight = 400;

}  // namespace

DesignStudyPanel::DesignStudyPanel(QWidget* parent)
    : QWidget(parent),
      vary_(new QPlainTextEdit),
      limits_(new QPlainTextEdit),
      backend_(new QLineEdit),
      keep_variants_(new QCheckBox(tr("keep each variant's folder"))),
      design_(new QComboBox),
      samples_(new QSpinBox),
      seed_(new QSpinBox),
      threads_(new QSpinBox),
      folder_(new QLineEdit),
      run_(new QPushButton(tr("Run study"))),
      cancel_(new QPushButton(tr("Cancel"))),
      progress_(new QProgressBar),
      status_(new QLabel),
      table_view_(new QTableWidget),
      column_(new QComboBox),
      plot_(new QLabel),
      timer_(new QTimer(this)) {
  setObjectName("designStudyPanel");
  vary_->setObjectName("studyVary");
  vary_->setPlaceholderText(tr("NAME=FROM:TO:COUNT, one a line: l=0.05:0.3:6"));
  vary_->setToolTip(
      tr("The quantities varied (gesim sweep --vary): a parameter of the model or a numeric "
         "setting, each NAME=FROM:TO:COUNT (lhs: NAME=FROM:TO)"));
  vary_->setMaximumHeight(4 * vary_->fontMetrics().lineSpacing() + 12);
  limits_->setObjectName("studyLimits");
  limits_->setPlaceholderText(tr("OUTPUT=MIN:MAX, one a line (optional): piston=0.2:0.5"));
  limits_->setToolTip(
      tr("Ranges the outputs must stay in (gesim sweep --limit): a variant that leaves one "
         "fails with kind limit at the first time it does"));
  limits_->setMaximumHeight(3 * limits_->fontMetrics().lineSpacing() + 12);
  backend_->setObjectName("studyBackend");
  backend_->setPlaceholderText(tr("config's, else auto (chosen once for every variant)"));
  backend_->setToolTip(
      tr("Every variant's backend (gesim sweep --backend): dense-lapack, or "
         "terminal=dense-blis,structural=dense-small"));
  keep_variants_->setObjectName("studyKeepVariants");
  keep_variants_->setToolTip(
      tr("Keep each variant's summary.json and trajectory.csv in FOLDER/variants/K (gesim sweep "
         "--trajectories)"));
  design_->setObjectName("studyDesign");
  for (const run::Design d : {run::Design::kGrid, run::Design::kLatinHypercube}) {
    design_->addItem(QString::fromLatin1(run::ToString(d)), QString::fromLatin1(run::ToString(d)));
  }
  design_->setToolTip(tr("grid: every combination of the counts; lhs: a Latin hypercube"));
  samples_->setObjectName("studySamples");
  samples_->setRange(1, static_cast<int>(run::kMaxDesignPoints));
  samples_->setValue(20);
  seed_->setObjectName("studySeed");
  seed_->setRange(0, 2147483647);
  seed_->setValue(1);
  threads_->setObjectName("studyThreads");
  threads_->setRange(1, std::max(1, static_cast<int>(std::thread::hardware_concurrency())));
  threads_->setValue(1);
  threads_->setToolTip(tr("Variants run at once (the table is the same whatever the number)"));
  folder_->setObjectName("studyFolder");
  folder_->setPlaceholderText(tr("study (beside the model)"));
  folder_->setToolTip(tr("Where study.csv and study.json go; relative to the model's folder"));
  run_->setObjectName("studyRun");
  cancel_->setObjectName("studyCancel");
  cancel_->setEnabled(false);
  progress_->setObjectName("studyProgress");
  progress_->setRange(0, 1);
  progress_->setValue(0);
  progress_->setFormat(QStringLiteral("%v / %m"));
  status_->setObjectName("studyStatus");
  status_->setWordWrap(true);
  status_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  table_view_->setObjectName("studyTable");
  table_view_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  column_->setObjectName("studyColumn");
  column_->setToolTip(tr("The column of the table plotted against the varied quantities"));
  plot_->setObjectName("studyPlot");
  plot_->setMinimumSize(160, 100);
  plot_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Ignored);  // the pixmap follows it
  plot_->setAlignment(Qt::AlignCenter);
  plot_->installEventFilter(this);

  auto* browse = new QPushButton(tr("\u2026"));
  browse->setObjectName("studyBrowse");
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString dir = QFileDialog::getExistingDirectory(this, tr("Folder for the study"));
    if (!dir.isEmpty()) folder_->setText(dir);
  });
  auto* form = new QFormLayout;
  form->addRow(tr("Vary:"), vary_);
  auto* design_row = new QHBoxLayout;
  design_row->addWidget(design_);
  design_row->addWidget(new QLabel(tr("samples:")));
  design_row->addWidget(samples_);
  design_row->addWidget(new QLabel(tr("seed:")));
  design_row->addWidget(seed_);
  design_row->addWidget(new QLabel(tr("threads:")));
  design_row->addWidget(threads_);
  design_row->addStretch(1);
  form->addRow(tr("Design:"), design_row);
  form->addRow(tr("Limits:"), limits_);
  auto* backend_row = new QHBoxLayout;
  backend_row->addWidget(backend_, 1);
  backend_row->addWidget(keep_variants_);
  form->addRow(tr("Backend:"), backend_row);
  auto* folder_row = new QHBoxLayout;
  folder_row->addWidget(folder_, 1);
  folder_row->addWidget(browse);
  form->addRow(tr("Folder:"), folder_row);
  auto* run_row = new QHBoxLayout;
  run_row->addWidget(run_);
  run_row->addWidget(cancel_);
  run_row->addWidget(progress_, 1);
  // Three columns, so that the table and the plot have the dock's whole height: the form, the
  // table, the plot.
  auto* form_side = new QWidget;
  auto* form_layout = new QVBoxLayout(form_side);
  form_layout->setContentsMargins(0, 0, 0, 0);
  form_layout->addLayout(form);
  form_layout->addLayout(run_row);
  form_layout->addWidget(status_);
  form_layout->addStretch(1);
  auto* plot_side = new QWidget;
  auto* plot_layout = new QVBoxLayout(plot_side);
  plot_layout->setContentsMargins(0, 0, 0, 0);
  auto* save_plot = new QPushButton(tr("Save plot\u2026"));
  save_plot->setObjectName("studySavePlot");
  save_plot->setToolTip(tr("Save the plot as PNG or SVG (by the file name's suffix)"));
  plot_path_question_ = [this] {
    return QFileDialog::getSaveFileName(this, tr("Save plot"), QString(),
                                        tr("PNG or SVG (*.png *.svg)"));
  };
  connect(save_plot, &QPushButton::clicked, this, [this] {
    const QString path = plot_path_question_();
    QString error;
    if (!path.isEmpty() && !SavePlot(path, &error)) status_->setText(tr("error: %1").arg(error));
  });
  auto* plot_bar = new QHBoxLayout;
  plot_bar->addWidget(column_, 1);
  plot_bar->addWidget(save_plot);
  plot_layout->addLayout(plot_bar);
  plot_layout->addWidget(plot_, 1);
  auto* columns = new QSplitter(Qt::Horizontal);
  columns->setObjectName("studySplitter");
  columns->addWidget(form_side);
  columns->addWidget(table_view_);
  columns->addWidget(plot_side);
  columns->setStretchFactor(0, 2);
  columns->setStretchFactor(1, 3);
  columns->setStretchFactor(2, 2);
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(4, 4, 4, 4);
  layout->addWidget(columns, 1);

  connect(design_, &QComboBox::currentIndexChanged, this, &DesignStudyPanel::UpdateDesignFields);
  connect(run_, &QPushButton::clicked, this, [this] { Start(); });
  connect(cancel_, &QPushButton::clicked, this, &DesignStudyPanel::Cancel);
  connect(column_, &QComboBox::currentIndexChanged, this, &DesignStudyPanel::ShowPlot);
  timer_->setInterval(100);
  connect(timer_, &QTimer::timeout, this, &DesignStudyPanel::Poll);
  UpdateDesignFields();
}

// The worker (a member) cancels and joins in its destructor; stop the timer first.
DesignStudyPanel::~DesignStudyPanel() { timer_->stop(); }

void DesignStudyPanel::UpdateDesignFields() {
  const bool lhs = design_->currentData().toString() == QLatin1String("lhs");
  samples_->setEnabled(lhs && !running());
  seed_->setEnabled(lhs && !running());
}

bool DesignStudyPanel::Spec(run::StudySpec* spec, QString* error) const {
  *spec = {};
  const auto design = run::ParseDesign(design_->currentData().toString().toStdString());
  if (!design) {
    if (error) *error = tr("design: choose grid or lhs");
    return false;
  }
  spec->design = *design;
  const QStringList lines = vary_->toPlainText().split('\n');
  for (int i = 0; i < lines.size(); ++i) {
    const QString line = lines[i].trimmed();
    if (line.isEmpty()) continue;
    try {
      spec->variations.push_back(run::ParseVariation(line.toStdString()));
    } catch (const std::exception& e) {
      if (error) *error = tr("vary, line %1: %2").arg(i + 1).arg(QString::fromStdString(e.what()));
      return false;
    }
  }
  if (spec->variations.empty()) {
    if (error) *error = tr("vary: write at least one NAME=FROM:TO:COUNT line, e.g. l=0.05:0.3:6");
    return false;
  }
  const QStringList limit_lines = limits_->toPlainText().split('\n');
  for (int i = 0; i < limit_lines.size(); ++i) {
    const QString line = limit_lines[i].trimmed();
    if (line.isEmpty()) continue;
    try {
      spec->limits.push_back(run::ParseOutputLimit(line.toStdString()));
    } catch (const std::exception& e) {
      if (error) {
        *error = tr("limits, line %1: %2").arg(i + 1).arg(QString::fromStdString(e.what()));
      }
      return false;
    }
  }
  // One choice for every variant, as one --backend of gesim sweep (KEY=NAME parts by commas).
  if (!backend_->text().trimmed().isEmpty()) {
    spec->backends = {backend_->text().trimmed().toStdString()};
  }
  if (spec->design == run::Design::kLatinHypercube) {
    spec->samples = samples_->value();
    spec->seed = static_cast<std::uint64_t>(seed_->value());
  }
  return true;
}

bool DesignStudyPanel::Folder(const std::string& file, std::string* dir, QString* error) const {
  QString text = folder_->text().trimmed();
  if (text.isEmpty()) text = QStringLiteral("study");
  const std::string path = text.toStdString();
  if (QDir::isAbsolutePath(text)) {
    *dir = path;
    return true;
  }
  if (file.empty()) {
    if (error) *error = tr("folder: save the model first (the folder '%1' is beside it)").arg(text);
    return false;
  }
  *dir = run::BesideModel(file, path);
  return true;
}

bool DesignStudyPanel::Start() {
  std::string file;
  model::Model m;
  if (!source_ || !source_(&file, &m)) {
    status_->setText(tr("Design study: no model to study"));
    return false;
  }
  return Start(file, model::WriteModelText(m));
}

bool DesignStudyPanel::Start(const std::string& file, const std::string& text) {
  if (running()) {
    status_->setText(tr("a study is going already; cancel it first"));
    return false;
  }
  run::StudySpec spec;
  QString error;
  run::StudyOptions options;
  if (!Spec(&spec, &error) || !Folder(file, &options.out_dir, &error)) {
    status_->setText(tr("error: %1").arg(error));
    return false;
  }
  options.threads = threads_->value();
  options.trajectories = keep_variants_->isChecked();
  std::optional<run::DesignStudy> study;
  try {
    study = run::DesignStudy::Prepare(file, text, spec);
  } catch (const std::exception& e) {
    status_->setText(tr("error: %1").arg(QString::fromStdString(e.what())));
    return false;
  }
  if (!study->base().coherent()) {
    QStringList lines;
    for (const Diagnostic& d : study->base().diagnostics) {
      if (d.severity == Diagnostic::Severity::kError) {
        lines << QString::fromStdString(d.Format(file));
      }
    }
    lines << tr("error: incoherent model; nothing was run");
    status_->setText(lines.join('\n'));
    return false;
  }
  const int total = static_cast<int>(study->variants().size());
  if (!worker_.Start(std::move(*study), std::move(options), [this] {
        QMetaObject::invokeMethod(this, &DesignStudyPanel::Poll, Qt::QueuedConnection);
      })) {
    return false;
  }
  running_ = true;
  progress_->setRange(0, total);
  progress_->setValue(0);
  status_->setText(tr("running %1 variants").arg(total));
  SetRunning(true);
  timer_->start();
  return true;
}

void DesignStudyPanel::Cancel() {
  if (!running()) return;
  worker_.Cancel();
  status_->setText(tr("cancel requested"));
  cancel_->setEnabled(false);
}

void DesignStudyPanel::SetRunning(bool running) {
  run_->setEnabled(!running);
  cancel_->setEnabled(running);
  for (QWidget* w : std::initializer_list<QWidget*>{vary_, limits_, backend_, keep_variants_,
                                                    design_, threads_, folder_}) {
    w->setEnabled(!running);
  }
  UpdateDesignFields();
  emit RunningChanged(running);
}

void DesignStudyPanel::Poll() {
  if (!running_) return;
  const StudyWorker::Snapshot s = worker_.Poll();
  progress_->setValue(std::min(s.done, s.total));
  if (!s.finished) return;
  running_ = false;
  timer_->stop();
  last_ok_ = s.ok;
  last_cancelled_ = s.cancelled;
  if (s.ok && worker_.outcome()) {
    const run::StudyOutcome& outcome = *worker_.outcome();
    table_ = outcome.table;
    csv_path_ = QString::fromStdString(outcome.csv_path);
    json_path_ = QString::fromStdString(outcome.json_path);
    status_->setText(tr("%1 variants: %2 assembled, %3 failed; wrote %4 and %5")
                         .arg(outcome.table.rows.size())
                         .arg(outcome.assembled)
                         .arg(outcome.failed)
                         .arg(csv_path_, json_path_));
    ShowTable();
  } else if (s.cancelled) {
    status_->setText(
        tr("cancelled after %1 of %2 variants; no table was written").arg(s.done).arg(s.total));
  } else {
    status_->setText(tr("error: %1").arg(QString::fromStdString(s.error)));
  }
  SetRunning(false);
  emit Finished(s.ok);
}

void DesignStudyPanel::ScalePlot() {
  if (plot_image_.isNull()) return;
  plot_->setPixmap(QPixmap::fromImage(plot_image_)
                       .scaled(plot_->size(), Qt::KeepAspectRatio, Qt::SmoothTransformation));
}

bool DesignStudyPanel::eventFilter(QObject* watched, QEvent* event) {
  if (watched == plot_ && event->type() == QEvent::Resize) ScalePlot();  // follows its room
  return QWidget::eventFilter(watched, event);
}

bool DesignStudyPanel::SavePlot(const QString& path, QString* error) const {
  if (table_.rows.empty() || column_->currentText().isEmpty()) {
    if (error) *error = tr("Save plot: run a study first");
    return false;
  }
  output::PlotOptions options;
  options.width = kPlotWidth;
  options.height = kPlotHeight;
  std::string bytes;
  try {
    const output::Chart chart =
        output::LayOutStudyChart(table_, column_->currentText().toStdString(), options);
    bytes = path.endsWith(QLatin1String(".svg"), Qt::CaseInsensitive) ? output::RenderSvg(chart)
                                                                      : output::RenderPng(chart);
  } catch (const std::exception& e) {
    if (error) *error = tr("Save plot: %1").arg(QString::fromStdString(e.what()));
    return false;
  }
  return SaveBytesAtomically(path, QByteArray::fromStdString(bytes), error);
}

QString DesignStudyPanel::TableCsv() const {
  return QString::fromStdString(output::FormatStudyCsv(table_));
}

QString DesignStudyPanel::status() const { return status_->text(); }

void DesignStudyPanel::ShowTable() {
  QStringList header{tr("variant")};
  for (const std::string& q : table_.quantities) header << QString::fromStdString(q);
  header << tr("status") << tr("group") << tr("time") << tr("step") << tr("kind") << tr("reason")
         << tr("max_residual");
  for (const std::string& o : table_.outputs) {
    for (const char* part : {":min", ":max", ":final"}) {
      header << QString::fromStdString(o) + QLatin1String(part);
    }
  }
  table_view_->clear();
  table_view_->setColumnCount(static_cast<int>(header.size()));
  table_view_->setHorizontalHeaderLabels(header);
  table_view_->setRowCount(static_cast<int>(table_.rows.size()));
  for (int r = 0; r < static_cast<int>(table_.rows.size()); ++r) {
    const output::StudyRow& row = table_.rows[static_cast<std::size_t>(r)];
    QStringList cells{QString::number(row.variant)};
    for (double v : row.values) cells << Number(v);
    cells << (row.assembled ? tr("assembled") : tr("failed")) << QString::fromStdString(row.group)
          << Number(row.time) << (row.step >= 0 ? QString::number(row.step) : QString())
          << QString::fromStdString(row.kind) << QString::fromStdString(row.reason)
          << Number(row.max_residual);
    for (std::size_t o = 0; o < table_.outputs.size(); ++o) {
      if (o < row.outputs.size()) {
        cells << Number(row.outputs[o].min) << Number(row.outputs[o].max)
              << Number(row.outputs[o].final);
      } else {
        cells << QString() << QString() << QString();
      }
    }
    for (int c = 0; c < static_cast<int>(cells.size()) && c < header.size(); ++c) {
      auto* item = new QTableWidgetItem(cells[c]);
      if (!row.assembled) item->setForeground(Qt::darkRed);
      table_view_->setItem(r, c, item);
    }
  }
  table_view_->resizeColumnsToContents();
  const QString before = column_->currentText();
  {
    const QSignalBlocker block(column_);
    column_->clear();
    for (const std::string& c : output::StudyColumns(table_)) {
      column_->addItem(QString::fromStdString(c));
    }
    const int keep = column_->findText(before);
    column_->setCurrentIndex(keep >= 0 ? keep : 0);
  }
  ShowPlot();
}

void DesignStudyPanel::ShowPlot() {
  plot_image_ = QImage();
  plot_->clear();
  if (table_.rows.empty() || column_->currentText().isEmpty()) return;
  output::PlotOptions options;
  options.width = kPlotWidth;
  options.height = kPlotHeight;
  try {
    const output::Chart chart =
        output::LayOutStudyChart(table_, column_->currentText().toStdString(), options);
    // Cairo's PNG, the picture `gesim plot STUDY -o X.png` writes (Qt Svg would fill the SVG's
    // clip path: it implements SVG Tiny, which has none).
    const std::string png = output::RenderPng(chart);
    plot_image_ = QImage::fromData(reinterpret_cast<const uchar*>(png.data()),
                                   static_cast<int>(png.size()), "PNG");
    ScalePlot();
  } catch (const std::exception& e) {
    // Three or more quantities varied, say: the table stands without a plot.
    plot_->setText(tr("no plot: %1").arg(QString::fromStdString(e.what())));
  }
}

}  // namespace gesim::studio
