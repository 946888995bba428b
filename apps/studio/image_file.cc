#include "image_file.h"

#include <QBuffer>
#include <QFile>
#include <QImage>
#include <QObject>
#include <exception>
#include <string_view>

#include "gesim/core/atomic_file.h"

namespace gesim::studio {

bool SaveBytesAtomically(const QString& path, const QByteArray& bytes, QString* error) {
  try {
    WriteFileAtomically(QFile::encodeName(path).toStdString(),
                        std::string_view(bytes.constData(), static_cast<size_t>(bytes.size())));
  } catch (const std::exception& e) {
    if (error != nullptr) *error = QString::fromStdString(e.what());
    return false;
  }
  return true;
}

bool SavePngAtomically(const QImage& image, const QString& path, QString* error) {
  QByteArray bytes;
  QBuffer buffer(&bytes);
  if (image.isNull() || !buffer.open(QIODevice::WriteOnly) || !image.save(&buffer, "PNG")) {
    if (error != nullptr) *error = QObject::tr("%1: the PNG could not be encoded").arg(path);
    return false;
  }
  buffer.close();
  return SaveBytesAtomically(path, bytes, error);
}

}  // namespace gesim::studio
