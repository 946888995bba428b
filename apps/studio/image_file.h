// Writes an image or other bytes to a file whole or not at all, through gesim's atomic file
// writer (core/atomic_file.h): a failed or interrupted write never leaves a half-written file,
// and an earlier file at the path stays as it was.
#ifndef GESIM_APPS_STUDIO_IMAGE_FILE_H_
#define GESIM_APPS_STUDIO_IMAGE_FILE_H_

#include <QByteArray>
#include <QString>

class QImage;

namespace gesim::studio {

// False with `error` saying why (the library's message, naming the path) when the file cannot
// be written.
bool SaveBytesAtomically(const QString& path, const QByteArray& bytes, QString* error);

// Encodes `image` as PNG in memory, then writes it as SaveBytesAtomically does. False with
// `error` when the image cannot be encoded or the file cannot be written.
bool SavePngAtomically(const QImage& image, const QString& path, QString* error);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_IMAGE_FILE_H_
