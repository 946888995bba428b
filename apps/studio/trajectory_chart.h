// The trajectory chart of the results browser: chosen columns of a mechanism run's
// trajectory.csv (output::TrajectoryRecorder's columns: t, q:NAME, v:NAME, a:NAME) against t,
// one line per column with one point per recorded time step.
#ifndef GESIM_APPS_STUDIO_TRAJECTORY_CHART_H_
#define GESIM_APPS_STUDIO_TRAJECTORY_CHART_H_

#include <QStringList>

#include "gesim/output/trajectory_table.h"

class QChart;

namespace gesim::studio {

// The first `count` columns after t (the first coordinates), what the browser shows first.
QStringList DefaultTrajectoryColumns(const output::TrajectoryTable& table, int count = 3);

// A new chart (the caller owns it) with one line series per name of `columns` (named like the
// column; names the table does not have are skipped).
QChart* BuildTrajectoryChart(const output::TrajectoryTable& table, const QStringList& columns,
                             const QString& title);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_TRAJECTORY_CHART_H_
