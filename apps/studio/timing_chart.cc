#include "timing_chart.h"

#include <QBarCategoryAxis>
#include <QBoxPlotSeries>
#include <QBoxSet>
#include <QChart>
#include <QScatterSeries>
#include <QValueAxis>
#include <algorithm>

namespace gesim::studio {

QChart* BuildTimingChart(const std::vector<ConfigurationRow>& configurations,
                         const QString& title) {
  auto* chart = new QChart;
  chart->setTitle(title);
  auto* range = new QBoxPlotSeries;
  range->setName(kRangeSeriesName);
  auto* mean = new QScatterSeries;
  mean->setName(kMeanSeriesName);
  mean->setMarkerSize(9.0);
  QStringList categories;
  double top = 0.0;
  // Only configurations with a time get a category, so that category i is point i.
  for (const ConfigurationRow& c : configurations) {
    if (c.runs == 0) continue;
    const QString key = QString::fromStdString(c.key);
    const qreal x = static_cast<qreal>(categories.size());
    categories << key;
    // A flat box at the mean; the whiskers reach the best and the worst run.
    range->append(new QBoxSet(c.best_seconds, c.mean_seconds, c.mean_seconds, c.mean_seconds,
                              c.worst_seconds, key));
    mean->append(x, c.mean_seconds);
    top = std::max(top, c.worst_seconds);
  }
  chart->addSeries(range);
  chart->addSeries(mean);
  auto* x_axis = new QBarCategoryAxis;
  x_axis->append(categories);
  x_axis->setTitleText(QObject::tr("configuration"));
  x_axis->setLabelsAngle(-30);
  auto* y_axis = new QValueAxis;
  y_axis->setTitleText(QObject::tr("wall time (s)"));
  y_axis->setLabelFormat("%.3g");
  y_axis->setRange(0.0, top > 0.0 ? top * 1.1 : 1.0);
  chart->addAxis(x_axis, Qt::AlignBottom);
  chart->addAxis(y_axis, Qt::AlignLeft);
  for (QAbstractSeries* series : chart->series()) {
    series->attachAxis(x_axis);
    series->attachAxis(y_axis);
  }
  return chart;
}

}  // namespace gesim::studio
