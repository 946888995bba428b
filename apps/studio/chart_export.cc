#include "chart_export.h"

#include <QChart>
#include <QFileInfo>
#include <QGraphicsScene>
#include <QImage>
#include <QPainter>
#include <QSaveFile>
#include <QSvgGenerator>

namespace gesim::studio {
namespace {

void Draw(QChart* chart, QPainter* painter, QSize size) {
  painter->setRenderHint(QPainter::Antialiasing, true);
  painter->fillRect(QRect(QPoint(0, 0), size), Qt::white);
  chart->scene()->render(painter, QRectF(QPointF(0, 0), QSizeF(size)), chart->sceneBoundingRect(),
                         Qt::IgnoreAspectRatio);
}

}  // namespace

bool SaveChart(QChart* chart, const QString& path, QSize size, QString* error) {
  auto fail = [&](const QString& why) {
    if (error) *error = QObject::tr("Save chart %1: %2").arg(path, why);
    return false;
  };
  if (chart == nullptr || chart->scene() == nullptr) return fail(QObject::tr("no chart shown"));
  if (size.isEmpty()) return fail(QObject::tr("the size must be at least 1 x 1 pixel"));
  // Through QSaveFile: a reader never sees half an image.
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) return fail(file.errorString());
  if (QFileInfo(path).suffix().compare(QLatin1String("svg"), Qt::CaseInsensitive) == 0) {
    QSvgGenerator svg;
    svg.setOutputDevice(&file);
    svg.setSize(size);
    svg.setViewBox(QRect(QPoint(0, 0), size));
    svg.setTitle(chart->title());
    QPainter painter(&svg);
    Draw(chart, &painter, size);
    painter.end();
  } else {
    QImage image(size, QImage::Format_ARGB32);
    QPainter painter(&image);
    Draw(chart, &painter, size);
    painter.end();
    if (!image.save(&file, "PNG")) return fail(QObject::tr("the PNG could not be encoded"));
  }
  if (!file.commit()) return fail(file.errorString());
  return true;
}

}  // namespace gesim::studio
