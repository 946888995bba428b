#include "csv_export.h"

#include <QAbstractItemModel>
#include <exception>

#include "gesim/core/atomic_file.h"
#include "gesim/core/text.h"

namespace gesim::studio {

QString FormatCsv(const QAbstractItemModel& model) {
  QString out;
  auto line = [&out](const QStringList& fields) {
    for (qsizetype i = 0; i < fields.size(); ++i) {
      if (i > 0) out += ',';
      out += QString::fromStdString(CsvField(fields[i].toStdString()));
    }
    out += QStringLiteral("\r\n");
  };
  const int columns = model.columnCount();
  QStringList header;
  for (int c = 0; c < columns; ++c) {
    header << model.headerData(c, Qt::Horizontal, Qt::DisplayRole).toString();
  }
  line(header);
  for (int r = 0; r < model.rowCount(); ++r) {
    QStringList fields;
    for (int c = 0; c < columns; ++c) {
      fields << model.data(model.index(r, c), Qt::EditRole).toString();
    }
    line(fields);
  }
  return out;
}

bool ExportCsv(const QAbstractItemModel& model, const QString& path, QString* error) {
  try {
    WriteFileAtomically(path.toStdString(), FormatCsv(model).toStdString());
  } catch (const std::exception& e) {
    if (error != nullptr) *error = QString::fromStdString(e.what());
    return false;
  }
  return true;
}

bool ParseCsv(const QString& text, QList<QStringList>* rows, QString* error) {
  rows->clear();
  QStringList row;
  QString field;
  bool quoted = false;       // inside a quoted field
  bool after_quote = false;  // a quoted field just closed: only , or a line end may follow
  bool row_started = false;  // the current line has a field (so an empty last line is no row)
  int line = 1;
  auto fail = [&](const QString& what) {
    if (error != nullptr) *error = QStringLiteral("line %1: %2").arg(line).arg(what);
    return false;
  };
  for (qsizetype i = 0; i < text.size(); ++i) {
    const QChar c = text[i];
    if (quoted) {
      if (c == '"') {
        if (i + 1 < text.size() && text[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          quoted = false;
          after_quote = true;
        }
      } else {
        if (c == '\n') ++line;
        field += c;
      }
      continue;
    }
    if (c == ',') {
      row << field;
      field.clear();
      after_quote = false;
      row_started = true;
    } else if (c == '\r' || c == '\n') {
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      row << field;
      rows->append(row);
      row.clear();
      field.clear();
      after_quote = false;
      row_started = false;
      ++line;
    } else if (after_quote) {
      return fail(QStringLiteral("text after the closing quote of a field"));
    } else if (c == '"' && field.isEmpty()) {
      quoted = true;
      row_started = true;
    } else {
      field += c;
      row_started = true;
    }
  }
  if (quoted) return fail(QStringLiteral("a quoted field is never closed"));
  if (row_started || !field.isEmpty()) {
    row << field;
    rows->append(row);
  }
  return true;
}

}  // namespace gesim::studio
