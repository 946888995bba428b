// Saves a Qt chart (the results browser's timing and trajectory charts) as an image of a given
// size: PNG (QImage) or SVG (QSvgGenerator), by the file name's suffix. The chart as laid out on
// screen is drawn scaled into the requested size.
#ifndef GESIM_APPS_STUDIO_CHART_EXPORT_H_
#define GESIM_APPS_STUDIO_CHART_EXPORT_H_

#include <QSize>
#include <QString>

class QChart;

namespace gesim::studio {

// `path` ending in .svg (any case) writes SVG, anything else PNG. False with `error` naming the
// file when it cannot be written, the chart is not shown in a view, or the size is empty.
bool SaveChart(QChart* chart, const QString& path, QSize size, QString* error);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_CHART_EXPORT_H_
