#include "trajectory_chart.h"

#include <QChart>
#include <QLineSeries>
#include <QList>
#include <QPointF>
#include <QValueAxis>
#include <algorithm>
#include <cmath>

namespace gesim::studio {

QStringList DefaultTrajectoryColumns(const output::TrajectoryTable& table, int count) {
  QStringList names;
  for (const std::string& name : table.names) {
    if (name == "t") continue;
    if (names.size() >= count) break;
    names << QString::fromStdString(name);
  }
  return names;
}

QChart* BuildTrajectoryChart(const output::TrajectoryTable& table, const QStringList& columns,
                             const QString& title) {
  auto* chart = new QChart;
  chart->setTitle(title);
  auto* x_axis = new QValueAxis;
  x_axis->setTitleText(QObject::tr("t (s)"));
  x_axis->setLabelFormat("%.3g");
  auto* y_axis = new QValueAxis;
  y_axis->setLabelFormat("%.3g");
  chart->addAxis(x_axis, Qt::AlignBottom);
  chart->addAxis(y_axis, Qt::AlignLeft);
  const int t = table.Find("t");
  if (t < 0) return chart;
  const std::vector<double>& time = table.columns[static_cast<std::size_t>(t)];
  double low = INFINITY, high = -INFINITY;
  for (const QString& name : columns) {
    const int c = table.Find(name.toStdString());
    if (c < 0 || c == t) continue;
    const std::vector<double>& values = table.columns[static_cast<std::size_t>(c)];
    QList<QPointF> points;
    points.reserve(static_cast<qsizetype>(values.size()));
    for (std::size_t r = 0; r < values.size(); ++r) {
      points.append(QPointF(time[r], values[r]));
      if (std::isfinite(values[r])) {
        low = std::min(low, values[r]);
        high = std::max(high, values[r]);
      }
    }
    auto* series = new QLineSeries;
    series->setName(name);
    series->replace(points);  // one update instead of one per point
    chart->addSeries(series);
    series->attachAxis(x_axis);
    series->attachAxis(y_axis);
  }
  if (!time.empty()) x_axis->setRange(time.front(), std::max(time.back(), time.front() + 1e-9));
  if (low <= high) {
    const double pad = high > low ? 0.05 * (high - low) : 0.5;
    y_axis->setRange(low - pad, high + pad);
    y_axis->applyNiceNumbers();
  }
  return chart;
}

}  // namespace gesim::studio
