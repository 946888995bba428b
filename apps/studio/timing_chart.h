// The timing chart of the results browser: wall time against configuration for one model and
// scenario. Per configuration, a point at the mean of its successful runs and a whisker from the
// best to the worst; a configuration with no successful run has neither.
#ifndef GESIM_APPS_STUDIO_TIMING_CHART_H_
#define GESIM_APPS_STUDIO_TIMING_CHART_H_

#include <QString>
#include <vector>

#include "results_database.h"

class QChart;

namespace gesim::studio {

// Names of the chart's series, for the tests and the legend.
inline constexpr const char* kMeanSeriesName = "mean";
inline constexpr const char* kRangeSeriesName = "best to worst";

// A new chart (the caller owns it, e.g. through QChartView::setChart). The x axis lists the
// configurations in order; point i of the mean series is configuration i's mean in seconds.
QChart* BuildTimingChart(const std::vector<ConfigurationRow>& configurations, const QString& title);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_TIMING_CHART_H_
