#include "results_browser.h"

#include <QAction>
#include <QChart>
#include <QChartView>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QGraphicsLineItem>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QItemSelectionModel>
#include <QLabel>
#include <QListWidget>
#include <QMouseEvent>
#include <QPushButton>
#include <QSortFilterProxyModel>
#include <QSplitter>
#include <QTabWidget>
#include <QTableView>
#include <QVBoxLayout>
#include <exception>

#include "chart_export.h"
#include "csv_export.h"
#include "gesim/output/trajectory_file.h"
#include "results_table_model.h"
#include "timing_chart.h"
#include "trajectory_chart.h"

namespace gesim::studio {

namespace {

QString Q(const std::string& text) { return QString::fromStdString(text); }

std::size_t Index(ResultsBrowser::Table which) { return static_cast<std::size_t>(which); }

const char* TableFileName(ResultsBrowser::Table which) {
  switch (which) {
    case ResultsBrowser::Table::kRuns:
      return "runs.csv";
    case ResultsBrowser::Table::kGroupTimings:
      return "group_timings.csv";
    case ResultsBrowser::Table::kConfigurations:
      return "configurations.csv";
    case ResultsBrowser::Table::kTrainingSamples:
      return "training_samples.csv";
  }
  return "table.csv";
}

// Index 0 of a filter box is "every value"; the others carry their value as item data, so that
// the mechanisms' empty scenario is a value of its own.
std::optional<std::string> FilterValue(const QComboBox* box) {
  if (box->currentIndex() <= 0) return std::nullopt;
  return box->currentData().toString().toStdString();
}

void FillBox(QComboBox* box, const QString& all, const std::vector<std::string>& values,
             const std::optional<std::string>& keep, const QString& empty_label) {
  const QSignalBlocker block(box);
  box->clear();
  box->addItem(all);
  int selected = 0;
  for (const std::string& value : values) {
    box->addItem(value.empty() ? empty_label : Q(value), Q(value));
    if (keep && *keep == value) selected = box->count() - 1;
  }
  if (keep && selected == 0) {
    // A value not in the database still filters (to nothing), as asked.
    box->addItem(keep->empty() ? empty_label : Q(*keep), Q(*keep));
    selected = box->count() - 1;
  }
  box->setCurrentIndex(selected);
}

}  // namespace

ResultsBrowser::ResultsBrowser(QWidget* parent)
    : QWidget(parent),
      path_label_(new QLabel(tr("No database open"))),
      summary_(new QLabel),
      group_title_(new QLabel(tr("Group and routine times: select a run"))),
      model_filter_(new QComboBox),
      scenario_filter_(new QComboBox),
      tabs_(new QTabWidget),
      timing_view_(new QChartView),
      trajectory_view_(new QChartView),
      trajectory_columns_(new QListWidget) {
  setObjectName("resultsBrowser");
  path_label_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  model_filter_->setObjectName("modelFilter");
  scenario_filter_->setObjectName("scenarioFilter");
  model_filter_->addItem(tr("(all models)"));
  scenario_filter_->addItem(tr("(all scenarios)"));
  scenario_filter_->setSizeAdjustPolicy(QComboBox::AdjustToMinimumContentsLengthWithIcon);
  scenario_filter_->setMinimumContentsLength(16);
  auto* refresh = new QPushButton(tr("Refresh"));
  refresh->setObjectName("refreshResults");
  auto* export_button = new QPushButton(tr("Export CSV\u2026"));
  export_button->setObjectName("exportCsv");
  export_button->setToolTip(tr("Write the table shown to a CSV file"));
  // Clicking must leave the focus on the table it exports (the group table on the Runs tab).
  export_button->setFocusPolicy(Qt::NoFocus);

  auto* filters = new QHBoxLayout;
  filters->addWidget(new QLabel(tr("Model")));
  filters->addWidget(model_filter_, 1);
  filters->addWidget(new QLabel(tr("Scenario")));
  filters->addWidget(scenario_filter_, 2);
  filters->addWidget(refresh);
  filters->addWidget(export_button);
  auto* chart_button = new QPushButton(tr("Save chart\u2026"));
  chart_button->setObjectName("saveChart");
  chart_button->setToolTip(
      tr("Save the timing or trajectory chart shown as PNG or SVG (by the file name's suffix)"));
  filters->addWidget(chart_button);

  auto* runs = new QSplitter(Qt::Vertical);
  runs->addWidget(MakeView(Table::kRuns, "runsTable"));
  auto* groups = new QWidget;
  auto* groups_layout = new QVBoxLayout(groups);
  groups_layout->setContentsMargins(0, 0, 0, 0);
  groups_layout->addWidget(group_title_);
  groups_layout->addWidget(MakeView(Table::kGroupTimings, "groupTimingsTable"));
  runs->addWidget(groups);
  tabs_->addTab(runs, tr("Runs"));
  tabs_->addTab(MakeView(Table::kConfigurations, "configurationsTable"), tr("Configurations"));
  tabs_->addTab(MakeView(Table::kTrainingSamples, "trainingSamplesTable"), tr("Training samples"));
  timing_view_->setObjectName("timingChart");
  timing_view_->setRenderHint(QPainter::Antialiasing);
  tabs_->addTab(timing_view_, tr("Timing chart"));
  auto* trajectory = new QSplitter(Qt::Horizontal);
  trajectory_columns_->setObjectName("trajectoryColumns");
  trajectory_columns_->setToolTip(tr("Tick the columns to plot against t"));
  trajectory->addWidget(trajectory_columns_);
  trajectory_view_->setObjectName("trajectoryChart");
  trajectory_view_->setRenderHint(QPainter::Antialiasing);
  trajectory->addWidget(trajectory_view_);
  trajectory->setStretchFactor(0, 1);
  trajectory->setStretchFactor(1, 4);
  trajectory->setSizes({200, 800});
  tabs_->addTab(trajectory, tr("Trajectory"));

  auto* layout = new QVBoxLayout(this);
  layout->addWidget(path_label_);
  layout->addLayout(filters);
  layout->addWidget(summary_);
  layout->addWidget(tabs_, 1);

  export_path_question_ = [this](const QString& suggested) {
    return QFileDialog::getSaveFileName(this, tr("Export table"), suggested,
                                        tr("CSV files (*.csv)"));
  };
  connect(refresh, &QPushButton::clicked, this, &ResultsBrowser::Refresh);
  connect(chart_button, &QPushButton::clicked, this, [this] {
    QChart* chart = tabs_->currentWidget() == timing_view_ ? timing_chart() : trajectory_chart();
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Save chart"), QString(), tr("PNG images (*.png);;SVG drawings (*.svg)"));
    if (path.isEmpty()) return;
    QString error;
    const QSize size =
        (tabs_->currentWidget() == timing_view_ ? timing_view_ : trajectory_view_)->size();
    if (!SaveChartAs(chart, path, size * 2, &error)) emit Message(error);
  });
  trajectory_view_->viewport()->installEventFilter(this);
  connect(export_button, &QPushButton::clicked, this, [this] { ExportTableAsked(CurrentTable()); });
  auto filter_changed = [this] { Reload(); };
  connect(model_filter_, &QComboBox::currentIndexChanged, this, filter_changed);
  connect(scenario_filter_, &QComboBox::currentIndexChanged, this, filter_changed);
  connect(tables_[Index(Table::kRuns)].view->selectionModel(),
          &QItemSelectionModel::currentRowChanged, this, [this] {
            ShowGroupTimings();
            // With every model shown, the chart follows the selected run's model and scenario.
            if (!filter().model || !filter().scenario) UpdateTimingChart();
          });
  connect(trajectory_columns_, &QListWidget::itemChanged, this,
          &ResultsBrowser::UpdateTrajectoryChart);
}

ResultsBrowser::~ResultsBrowser() = default;

QTableView* ResultsBrowser::MakeView(Table which, const QString& name) {
  TableParts& parts = tables_[Index(which)];
  parts.model = new ResultsTableModel(this);
  parts.proxy = new QSortFilterProxyModel(this);
  parts.proxy->setSourceModel(parts.model);
  parts.proxy->setSortRole(Qt::EditRole);  // numbers sort as numbers
  parts.view = new QTableView;
  parts.view->setObjectName(name);
  parts.view->setModel(parts.proxy);
  parts.view->setSortingEnabled(true);
  parts.view->sortByColumn(-1, Qt::AscendingOrder);  // the database's order until clicked
  parts.view->setSelectionBehavior(QAbstractItemView::SelectRows);
  parts.view->setSelectionMode(QAbstractItemView::SingleSelection);
  parts.view->setEditTriggers(QAbstractItemView::NoEditTriggers);
  parts.view->horizontalHeader()->setStretchLastSection(true);
  parts.view->verticalHeader()->setVisible(false);
  parts.view->setWordWrap(false);  // one line per row; long keys are elided
  parts.view->verticalHeader()->setDefaultSectionSize(parts.view->fontMetrics().height() + 6);
  auto* action = new QAction(tr("Export to CSV\u2026"), parts.view);
  connect(action, &QAction::triggered, this, [this, which] { ExportTableAsked(which); });
  parts.view->addAction(action);
  parts.view->setContextMenuPolicy(Qt::ActionsContextMenu);
  return parts.view;
}

bool ResultsBrowser::OpenDatabase(const QString& path, QString* error) {
  std::unique_ptr<ResultsDatabase> db;
  try {
    db = std::make_unique<ResultsDatabase>(ResultsDatabase::Open(path.toStdString()));
  } catch (const std::exception& e) {
    if (error != nullptr) *error = QString::fromStdString(e.what());
    emit Message(QString::fromStdString(e.what()));
    return false;
  }
  db_ = std::move(db);
  path_label_->setText(tr("Database: %1").arg(path));
  {
    const QSignalBlocker block_model(model_filter_);
    const QSignalBlocker block_scenario(scenario_filter_);
    model_filter_->setCurrentIndex(0);
    scenario_filter_->setCurrentIndex(0);
  }
  FillFilters();
  Reload();
  emit Message(tr("Opened %1").arg(path));
  return true;
}

void ResultsBrowser::Refresh() {
  if (!db_) return;
  const std::optional<int64_t> run = selected_run();
  FillFilters();
  Reload();
  if (run) SelectRun(*run);
}

void ResultsBrowser::FillFilters() {
  const ResultsFilter keep = filter();
  try {
    FillBox(model_filter_, tr("(all models)"), db_->Models(), keep.model, tr("(unnamed)"));
    FillBox(scenario_filter_, tr("(all scenarios)"), db_->Scenarios(), keep.scenario,
            tr("(none: mechanism)"));
  } catch (const std::exception& e) {
    emit Message(QString::fromStdString(e.what()));
  }
}

QString ResultsBrowser::database_path() const { return db_ ? Q(db_->path()) : QString(); }

ResultsFilter ResultsBrowser::filter() const {
  return {.model = FilterValue(model_filter_), .scenario = FilterValue(scenario_filter_)};
}

void ResultsBrowser::SetFilter(const ResultsFilter& wanted) {
  if (db_) {
    try {
      FillBox(model_filter_, tr("(all models)"), db_->Models(), wanted.model, tr("(unnamed)"));
      FillBox(scenario_filter_, tr("(all scenarios)"), db_->Scenarios(), wanted.scenario,
              tr("(none: mechanism)"));
    } catch (const std::exception& e) {
      emit Message(QString::fromStdString(e.what()));
    }
  }
  Reload();
}

void ResultsBrowser::Reload() {
  if (!db_) return;
  const ResultsFilter f = filter();
  try {
    runs_ = db_->Runs(f);
    QList<ResultsTableModel::Row> rows;
    for (const RunRow& r : runs_) {
      rows.append(
          {QVariant::fromValue<qlonglong>(r.id), Q(r.model), Q(r.scenario), Q(r.configuration),
           Q(r.mode), r.repetition,
           QStringLiteral("%1x%2").arg(r.explicit_threads_used).arg(r.implicit_threads_used),
           r.steps, NumberCell(r.wall_seconds),
           r.ok ? QStringLiteral("ok") : QStringLiteral("failed"), Q(r.failure), Q(r.machine),
           Q(r.sweep), Q(r.created)});
    }
    table(Table::kRuns)
        ->SetTable({tr("id"), tr("model"), tr("scenario"), tr("configuration"), tr("mode"),
                    tr("repetition"), tr("E x I used"), tr("steps"), tr("wall s"), tr("result"),
                    tr("failure"), tr("machine"), tr("sweep"), tr("created")},
                   std::move(rows));

    const std::vector<ConfigurationRow> configurations = db_->Configurations(f);
    QList<ResultsTableModel::Row> config_rows;
    for (const ConfigurationRow& c : configurations) {
      config_rows.append({Q(c.key), c.explicit_threads, c.implicit_threads, Q(c.backend), c.gpus,
                          Q(c.gpu_interface), c.runs, NumberCell(c.best_seconds),
                          NumberCell(c.mean_seconds), NumberCell(c.worst_seconds)});
    }
    table(Table::kConfigurations)
        ->SetTable({tr("configuration"), tr("E"), tr("I"), tr("backend"), tr("GPUs"),
                    tr("GPU interface"), tr("ok runs"), tr("best s"), tr("mean s"), tr("worst s")},
                   std::move(config_rows));

    QList<ResultsTableModel::Row> sample_rows;
    for (const TrainingSampleRow& row : db_->TrainingSamples()) {
      const store::TrainingSample& s = row.sample;
      sample_rows.append({Q(row.machine), Q(row.job), Q(s.routine), s.size, s.sparsity,
                          Q(s.pattern), Q(s.backend), s.implicit_threads, s.concurrent, s.calls,
                          NumberCell(s.seconds)});
    }
    table(Table::kTrainingSamples)
        ->SetTable(
            {tr("machine"), tr("job"), tr("routine"), tr("size"), tr("sparsity %"), tr("pattern"),
             tr("backend"), tr("I"), tr("concurrent"), tr("calls"), tr("s per call")},
            std::move(sample_rows));
    summary_->setText(tr("%1 runs, %2 configurations, %3 training samples")
                          .arg(runs_.size())
                          .arg(configurations.size())
                          .arg(table(Table::kTrainingSamples)->rowCount()));
  } catch (const std::exception& e) {
    emit Message(QString::fromStdString(e.what()));
  }
  ShowGroupTimings();
  UpdateTimingChart();
}

const RunRow* ResultsBrowser::CurrentRunRow() const {
  const TableParts& parts = tables_[Index(Table::kRuns)];
  const QModelIndex current = parts.view->selectionModel()->currentIndex();
  if (!current.isValid()) return nullptr;
  const int row = parts.proxy->mapToSource(current).row();
  if (row < 0 || static_cast<std::size_t>(row) >= runs_.size()) return nullptr;
  return &runs_[static_cast<std::size_t>(row)];
}

std::optional<int64_t> ResultsBrowser::selected_run() const {
  const RunRow* run = CurrentRunRow();
  if (run == nullptr) return std::nullopt;
  return run->id;
}

bool ResultsBrowser::SelectRun(int64_t run_id) {
  const TableParts& parts = tables_[Index(Table::kRuns)];
  for (std::size_t i = 0; i < runs_.size(); ++i) {
    if (runs_[i].id != run_id) continue;
    const QModelIndex index =
        parts.proxy->mapFromSource(parts.model->index(static_cast<int>(i), 0));
    parts.view->selectionModel()->setCurrentIndex(
        index, QItemSelectionModel::ClearAndSelect | QItemSelectionModel::Rows);
    return true;
  }
  return false;
}

void ResultsBrowser::ShowGroupTimings() {
  const RunRow* run = CurrentRunRow();
  QList<ResultsTableModel::Row> rows;
  if (run != nullptr && db_) {
    try {
      for (const GroupTimingRow& g : db_->GroupTimings(run->id)) {
        rows.append(
            {Q(g.group), g.size, g.sparsity, Q(g.backend), Q(g.routine),
             QVariant::fromValue<qlonglong>(g.calls), NumberCell(g.seconds),
             NumberCell(g.calls > 0 ? 1e6 * g.seconds / static_cast<double>(g.calls) : 0.0)});
      }
    } catch (const std::exception& e) {
      emit Message(QString::fromStdString(e.what()));
    }
    group_title_->setText(tr("Group and routine times of run %1 (%2, %3)")
                              .arg(run->id)
                              .arg(Q(run->model), Q(run->configuration)));
  } else {
    group_title_->setText(tr("Group and routine times: select a run"));
  }
  table(Table::kGroupTimings)
      ->SetTable({tr("group"), tr("size"), tr("sparsity %"), tr("backend"), tr("routine"),
                  tr("calls"), tr("seconds"), tr("us per call")},
                 std::move(rows));
}

void ResultsBrowser::UpdateTimingChart() {
  if (!db_) return;
  ResultsFilter f = filter();
  const RunRow* run = CurrentRunRow();
  if (run == nullptr && !runs_.empty()) run = &runs_.front();
  if (run != nullptr) {
    if (!f.model) f.model = run->model;
    if (!f.scenario) f.scenario = run->scenario;
  }
  std::vector<ConfigurationRow> configurations;
  if (f.model) {
    try {
      configurations = db_->Configurations(f);
    } catch (const std::exception& e) {
      emit Message(QString::fromStdString(e.what()));
    }
  }
  QString title = f.model ? Q(*f.model) : tr("no runs");
  if (f.scenario && !f.scenario->empty()) title += QStringLiteral(" \u2014 ") + Q(*f.scenario);
  ReplaceChart(timing_view_, BuildTimingChart(configurations, title));
}

bool ResultsBrowser::ShowTrajectory(const QString& trajectory_path, QString* error) {
  try {
    trajectory_ = output::ReadTrajectory(trajectory_path.toStdString());  // CSV or HDF5
  } catch (const std::exception& e) {
    if (error != nullptr) *error = QString::fromStdString(e.what());
    emit Message(QString::fromStdString(e.what()));
    return false;
  }
  trajectory_path_ = trajectory_path;
  const QStringList chosen = DefaultTrajectoryColumns(trajectory_);
  {
    const QSignalBlocker block(trajectory_columns_);
    trajectory_columns_->clear();
    for (const QString& name : trajectory_column_names()) {
      auto* item = new QListWidgetItem(name, trajectory_columns_);
      item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
      item->setCheckState(chosen.contains(name) ? Qt::Checked : Qt::Unchecked);
    }
  }
  UpdateTrajectoryChart();
  emit Message(tr("Trajectory %1: %2 time steps").arg(trajectory_path).arg(trajectory_.rows()));
  return true;
}

void ResultsBrowser::ClearTrajectory() {
  trajectory_ = {};
  trajectory_path_.clear();
  {
    const QSignalBlocker block(trajectory_columns_);
    trajectory_columns_->clear();
  }
  UpdateTrajectoryChart();
}

QStringList ResultsBrowser::trajectory_column_names() const {
  QStringList names;
  for (const std::string& name : trajectory_.names) {
    if (name != "t") names << Q(name);
  }
  return names;
}

void ResultsBrowser::SetTrajectoryColumns(const QStringList& columns) {
  {
    const QSignalBlocker block(trajectory_columns_);
    for (int i = 0; i < trajectory_columns_->count(); ++i) {
      QListWidgetItem* item = trajectory_columns_->item(i);
      item->setCheckState(columns.contains(item->text()) ? Qt::Checked : Qt::Unchecked);
    }
  }
  UpdateTrajectoryChart();
}

QStringList ResultsBrowser::trajectory_columns() const {
  QStringList names;
  for (int i = 0; i < trajectory_columns_->count(); ++i) {
    const QListWidgetItem* item = trajectory_columns_->item(i);
    if (item->checkState() == Qt::Checked) names << item->text();
  }
  return names;
}

void ResultsBrowser::UpdateTrajectoryChart() {
  const QFileInfo file(trajectory_path_);
  const QString title = trajectory_path_.isEmpty()
                            ? tr("no trajectory")
                            : file.dir().dirName() + QStringLiteral("/") + file.fileName();
  ReplaceChart(trajectory_view_, BuildTrajectoryChart(trajectory_, trajectory_columns(), title));
  cursor_item_ = nullptr;  // deleted with the old chart
  DrawCursor();
}

void ResultsBrowser::SetTrajectoryCursor(double t) {
  cursor_ = t;
  DrawCursor();
}

void ResultsBrowser::DrawCursor() {
  QChart* chart = trajectory_view_->chart();
  // A line item over the plot, not a series: the chart's series stay the trajectory's columns.
  if (cursor_item_ == nullptr) {
    cursor_item_ = new QGraphicsLineItem(chart);
    cursor_item_->setPen(QPen(QColor(255, 140, 0), 1.5));
    cursor_item_->setZValue(10);
    connect(chart, &QChart::plotAreaChanged, this, [this] { DrawCursor(); });
  }
  const auto x_axes = chart->axes(Qt::Horizontal);
  if (!cursor_ || trajectory_.rows() == 0 || x_axes.isEmpty()) {
    cursor_item_->hide();
    return;
  }
  const QRectF plot = chart->plotArea();
  const double x = chart->mapToPosition(QPointF(*cursor_, 0.0)).x();
  cursor_item_->setLine(x, plot.top(), x, plot.bottom());
  cursor_item_->setVisible(plot.left() <= x && x <= plot.right());
}

std::optional<double> ResultsBrowser::CursorX() const {
  if (cursor_item_ == nullptr || !cursor_item_->isVisible()) return std::nullopt;
  return cursor_item_->line().x1();
}

bool ResultsBrowser::ClickTrajectoryChart(QPointF pixel) {
  QChart* chart = trajectory_view_->chart();
  if (trajectory_.rows() == 0) return false;
  const QPointF in_chart = chart->mapFromScene(trajectory_view_->mapToScene(pixel.toPoint()));
  if (!chart->plotArea().contains(in_chart)) return false;
  const QPointF value = chart->mapToValue(in_chart);
  emit TrajectoryTimeClicked(value.x());
  return true;
}

bool ResultsBrowser::eventFilter(QObject* watched, QEvent* event) {
  if (watched == trajectory_view_->viewport() && event->type() == QEvent::MouseButtonPress) {
    const auto* mouse = static_cast<QMouseEvent*>(event);
    if (mouse->button() == Qt::LeftButton && ClickTrajectoryChart(mouse->position())) return true;
  }
  return QWidget::eventFilter(watched, event);
}

bool ResultsBrowser::SaveChartAs(QChart* chart, const QString& path, QSize size, QString* error) {
  if (!SaveChart(chart, path, size, error)) return false;
  emit Message(tr("Saved %1 (%2 x %3)").arg(path).arg(size.width()).arg(size.height()));
  return true;
}

void ResultsBrowser::ReplaceChart(QChartView* view, QChart* chart) {
  // QChartView::setChart releases the old chart without deleting it.
  QChart* old = view->chart();
  view->setChart(chart);
  delete old;
}

ResultsTableModel* ResultsBrowser::table(Table which) const { return tables_[Index(which)].model; }

QAbstractItemModel* ResultsBrowser::shown_table(Table which) const {
  return tables_[Index(which)].proxy;
}

QTableView* ResultsBrowser::view(Table which) const { return tables_[Index(which)].view; }

QChart* ResultsBrowser::timing_chart() const { return timing_view_->chart(); }

QChart* ResultsBrowser::trajectory_chart() const { return trajectory_view_->chart(); }

ResultsBrowser::Table ResultsBrowser::CurrentTable() const {
  switch (tabs_->currentIndex()) {
    case 1:
      return Table::kConfigurations;
    case 2:
      return Table::kTrainingSamples;
    default:
      // On the runs tab, the group table when it has the focus.
      return view(Table::kGroupTimings)->hasFocus() ? Table::kGroupTimings : Table::kRuns;
  }
}

bool ResultsBrowser::ExportTable(Table which, const QString& path, QString* error) {
  return ExportCsv(*shown_table(which), path, error);
}

bool ResultsBrowser::ExportTableAsked(Table which) {
  const QString folder = db_ ? QFileInfo(Q(db_->path())).absolutePath()
                             : QFileInfo(QStringLiteral(".")).absolutePath();
  const QString path = export_path_question_(folder + "/" + TableFileName(which));
  if (path.isEmpty()) return false;
  QString error;
  if (!ExportTable(which, path, &error)) {
    emit Message(error);
    return false;
  }
  emit Message(tr("Exported %1 rows to %2").arg(table(which)->rowCount()).arg(path));
  return true;
}

}  // namespace gesim::studio
