// A shown table as CSV (RFC 4180): a header line, then one line per row, fields separated by
// commas, a field holding a comma, a double quote or a line break written in double quotes with
// its quotes doubled, lines ending in CRLF. Cells are the model's edit role (the stored values,
// numbers to full precision), in the order the view shows them.
#ifndef GESIM_APPS_STUDIO_CSV_EXPORT_H_
#define GESIM_APPS_STUDIO_CSV_EXPORT_H_

#include <QList>
#include <QString>
#include <QStringList>

class QAbstractItemModel;

namespace gesim::studio {

// The CSV text of `model` (its horizontal header, then its rows).
QString FormatCsv(const QAbstractItemModel& model);

// Writes FormatCsv(model) to `path` atomically (UTF-8). False with `error` set when it cannot.
bool ExportCsv(const QAbstractItemModel& model, const QString& path, QString* error);

// Reads RFC 4180 text back into rows of fields (CRLF or LF line ends). False with `error` set
// ("line N: ...") on a quote that is never closed or text after a closing quote.
bool ParseCsv(const QString& text, QList<QStringList>* rows, QString* error);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_CSV_EXPORT_H_
