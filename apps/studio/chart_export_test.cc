// Charts saved as PNG and SVG of the requested size.
#include "chart_export.h"

#include <gtest/gtest.h>

#include <QApplication>
#include <QChart>
#include <QChartView>
#include <QDir>
#include <QFile>
#include <QImage>
#include <QLineSeries>

#include "studio_test_app.h"

namespace gesim::studio {
namespace {

TEST(ChartExport, PngAndSvgOfTheRequestedSize) {
  EnsureApplication();
  auto* chart = new QChart;
  auto* line = new QLineSeries;
  line->append(0, 0);
  line->append(1, 1);
  chart->addSeries(line);
  chart->createDefaultAxes();
  QChartView view(chart);  // owns the chart
  view.resize(400, 300);
  view.show();
  QApplication::processEvents();
  QString error;
  const QString png = TempPath("chart.png");
  ASSERT_TRUE(SaveChart(chart, png, QSize(640, 360), &error)) << error.toStdString();
  const QImage image(png);
  EXPECT_EQ(image.size(), QSize(640, 360));
  // Not blank: the line and the axes put more than one colour on it.
  bool varied = false;
  for (int y = 0; y < image.height() && !varied; y += 3) {
    for (int x = 0; x < image.width() && !varied; x += 3) {
      varied = image.pixel(x, y) != image.pixel(0, 0);
    }
  }
  EXPECT_TRUE(varied);

  const QString svg = TempPath("chart.SVG");
  ASSERT_TRUE(SaveChart(chart, svg, QSize(800, 450), &error)) << error.toStdString();
  QFile file(svg);
  ASSERT_TRUE(file.open(QIODevice::ReadOnly));
  const QByteArray text = file.readAll();
  EXPECT_TRUE(text.contains("<svg"));
  EXPECT_TRUE(text.contains("viewBox=\"0 0 800 450\"")) << text.left(600).toStdString();

  EXPECT_FALSE(SaveChart(chart, TempPath("none/chart.png"), QSize(10, 10), &error));
  EXPECT_TRUE(error.contains("none/chart.png")) << error.toStdString();
  EXPECT_FALSE(SaveChart(chart, TempPath("empty.png"), QSize(0, 10), &error));

  // A write that fails part way (the disk fills after 100 bytes) leaves nothing, PNG or SVG.
  const QString folder = TempPath("chart-full-disk");
  QDir().mkpath(folder);
  {
    const FileSizeLimit full(100);
    EXPECT_FALSE(SaveChart(chart, QDir(folder).filePath("chart.png"), QSize(640, 360), &error));
    EXPECT_TRUE(error.contains("chart.png")) << error.toStdString();
    EXPECT_FALSE(SaveChart(chart, QDir(folder).filePath("chart.svg"), QSize(640, 360), &error));
    EXPECT_TRUE(error.contains("chart.svg")) << error.toStdString();
  }
  EXPECT_EQ(FolderEntries(folder), QStringList());
}

}  // namespace
}  // namespace gesim::studio
