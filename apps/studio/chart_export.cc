#include "chart_export.h"

#include <QBuffer>
#include <QChart>
#include <QFileInfo>
#include <QGraphicsScene>
#include <QImage>
#include <QPainter>
#include <QSvgGenerator>

#include "image_file.h"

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
  // The library's messages name the path themselves.
  auto write_failed = [&](const QString& why) {
    if (error) *error = QObject::tr("Save chart: %1").arg(why);
    return false;
  };
  if (chart == nullptr || chart->scene() == nullptr) return fail(QObject::tr("no chart shown"));
  if (size.isEmpty()) return fail(QObject::tr("the size must be at least 1 x 1 pixel"));
  // Encoded in memory, then written whole or not at all (image_file.h): a failed write leaves
  // no half an image, and an earlier file stays as it was.
  QString why;
  if (QFileInfo(path).suffix().compare(QLatin1String("svg"), Qt::CaseInsensitive) == 0) {
    QByteArray bytes;
    QBuffer buffer(&bytes);
    if (!buffer.open(QIODevice::WriteOnly)) return fail(QObject::tr("the SVG could not be made"));
    QSvgGenerator svg;
    svg.setOutputDevice(&buffer);
    svg.setSize(size);
    svg.setViewBox(QRect(QPoint(0, 0), size));
    svg.setTitle(chart->title());
    QPainter painter(&svg);
    Draw(chart, &painter, size);
    painter.end();
    buffer.close();
    if (!SaveBytesAtomically(path, bytes, &why)) return write_failed(why);
  } else {
    QImage image(size, QImage::Format_ARGB32);
    QPainter painter(&image);
    Draw(chart, &painter, size);
    painter.end();
    if (!SavePngAtomically(image, path, &why)) return write_failed(why);
  }
  return true;
}

}  // namespace gesim::studio
