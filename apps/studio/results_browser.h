// The Results panel of gesim-studio: browses a gesim results database (read-only; docs/
// database.md) and a mechanism run's trajectory. Tables of runs (with the group/routine timings
// of the selected run), configurations (best/mean/worst over their runs) and training samples,
// filtered by model and scenario; a chart of wall time against configuration for the selected
// model and scenario; a chart of chosen trajectory columns against time. Every table exports to
// CSV (button or the tables' context menu).
#ifndef GESIM_APPS_STUDIO_RESULTS_BROWSER_H_
#define GESIM_APPS_STUDIO_RESULTS_BROWSER_H_

#include <QPointF>
#include <QSize>
#include <QString>
#include <QStringList>
#include <QWidget>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "gesim/output/trajectory_table.h"
#include "results_database.h"

class QAbstractItemModel;
class QChart;
class QChartView;
class QComboBox;
class QLabel;
class QGraphicsLineItem;
class QListWidget;
class QSortFilterProxyModel;
class QTabWidget;
class QTableView;

namespace gesim::studio {

class ResultsTableModel;

class ResultsBrowser : public QWidget {
  Q_OBJECT

 public:
  enum class Table { kRuns, kGroupTimings, kConfigurations, kTrainingSamples };
  // Asked for the CSV file name by Export (`suggested` is a name beside the database); ""
  // cancels. The default shows a QFileDialog; tests inject their answer.
  using ExportPathQuestion = std::function<QString(const QString& suggested)>;

  explicit ResultsBrowser(QWidget* parent = nullptr);
  ~ResultsBrowser() override;

  // Opens an existing gesim database read-only and shows it (filters reset). On failure keeps
  // what was shown and returns false with `error` naming the file and what is wrong.
  bool OpenDatabase(const QString& path, QString* error);
  // Reads the database again (after a run added rows), keeping the filters and selected run.
  void Refresh();
  // Reads a trajectory (trajectory.csv or trajectory.h5, told apart by the content) and charts
  // its first coordinates against time.
  bool ShowTrajectory(const QString& trajectory_path, QString* error);
  void ClearTrajectory();  // e.g. after a run that wrote none (a synthetic scenario)

  QString database_path() const;
  // Filters of the tables and the timing chart: unset is every model / scenario; scenario ""
  // selects the mechanism runs. Values not in the database select nothing.
  void SetFilter(const ResultsFilter& filter);
  ResultsFilter filter() const;
  // Selects the run with this id in the runs table (shows its group timings); false if not shown.
  bool SelectRun(int64_t run_id);
  std::optional<int64_t> selected_run() const;

  // The trajectory columns charted; names the trajectory lacks are ignored.
  void SetTrajectoryColumns(const QStringList& columns);
  QStringList trajectory_columns() const;
  QStringList trajectory_column_names() const;  // every column but t

  ResultsTableModel* table(Table which) const;
  QAbstractItemModel* shown_table(Table which) const;  // as the view shows it (sorted)
  QTableView* view(Table which) const;
  QChart* timing_chart() const;
  QChart* trajectory_chart() const;
  QTabWidget* tabs() const { return tabs_; }

  // The animation's time as a vertical line on the trajectory chart (kept through redraws);
  // nullopt when none is drawn. Clicking the chart emits TrajectoryTimeClicked with its time.
  void SetTrajectoryCursor(double t);
  std::optional<double> trajectory_cursor() const { return cursor_; }
  // The cursor's x in the chart's coordinates when drawn (tests); nullopt when hidden.
  std::optional<double> CursorX() const;
  // What a click at `pixel` of the trajectory chart's view does (tests); false off the plot.
  bool ClickTrajectoryChart(QPointF pixel);
  QChartView* trajectory_view() const { return trajectory_view_; }

  // Saves the timing or trajectory chart as PNG or SVG (chart_export.h) of `size` pixels.
  bool SaveChartAs(QChart* chart, const QString& path, QSize size, QString* error);

  void set_export_path_question(ExportPathQuestion ask) { export_path_question_ = std::move(ask); }
  // Writes the table as shown to `path` (csv_export.h). False with `error` set on failure.
  bool ExportTable(Table which, const QString& path, QString* error);
  // Asks for the file name, then exports; false when cancelled or failed (Message says why).
  bool ExportTableAsked(Table which);

 signals:
  // A line for the status bar: what was opened or exported, or what went wrong.
  void Message(const QString& text);
  void TrajectoryTimeClicked(double t);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  struct TableParts {
    ResultsTableModel* model = nullptr;
    QSortFilterProxyModel* proxy = nullptr;
    QTableView* view = nullptr;
  };
  QTableView* MakeView(Table which, const QString& name);
  void FillFilters();
  void Reload();  // the tables and the timing chart, from db_ and the filters
  void ShowGroupTimings();
  void UpdateTimingChart();
  void UpdateTrajectoryChart();
  void DrawCursor();
  Table CurrentTable() const;
  const RunRow* CurrentRunRow() const;
  static void ReplaceChart(QChartView* view, QChart* chart);

  std::unique_ptr<ResultsDatabase> db_;
  std::vector<RunRow> runs_;  // as in the runs table's model, row by row
  output::TrajectoryTable trajectory_;
  QString trajectory_path_;
  TableParts tables_[4];
  QLabel* path_label_;
  QLabel* summary_;
  QLabel* group_title_;
  QComboBox* model_filter_;
  QComboBox* scenario_filter_;
  QTabWidget* tabs_;
  QChartView* timing_view_;
  QChartView* trajectory_view_;
  QListWidget* trajectory_columns_;
  ExportPathQuestion export_path_question_;
  std::optional<double> cursor_;
  QGraphicsLineItem* cursor_item_ = nullptr;  // owned by the trajectory chart
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_RESULTS_BROWSER_H_
