#include "results_table_model.h"

#include <cmath>
#include <utility>

namespace gesim::studio {

ResultsTableModel::ResultsTableModel(QObject* parent) : QAbstractTableModel(parent) {}

void ResultsTableModel::SetTable(const QStringList& headers, QList<Row> rows) {
  beginResetModel();
  headers_ = headers;
  rows_ = std::move(rows);
  endResetModel();
}

int ResultsTableModel::rowCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(rows_.size());
}

int ResultsTableModel::columnCount(const QModelIndex& parent) const {
  return parent.isValid() ? 0 : static_cast<int>(headers_.size());
}

QVariant ResultsTableModel::data(const QModelIndex& index, int role) const {
  if (!index.isValid() || index.row() >= rows_.size()) return {};
  const Row& row = rows_[index.row()];
  if (index.column() >= row.size()) return {};
  const QVariant& value = row[index.column()];
  if (role == Qt::EditRole) return value;
  if (role == Qt::DisplayRole) {
    // Six significant digits read well for seconds; the edit role keeps all of them.
    if (value.typeId() == QMetaType::Double) return QString::number(value.toDouble(), 'g', 6);
    return value;
  }
  if (role == Qt::TextAlignmentRole && value.canConvert<double>() &&
      value.typeId() != QMetaType::QString) {
    return QVariant::fromValue(Qt::AlignRight | Qt::AlignVCenter);
  }
  return {};
}

QVariant ResultsTableModel::headerData(int section, Qt::Orientation orientation, int role) const {
  if (role != Qt::DisplayRole) return {};
  if (orientation == Qt::Horizontal) {
    return section < headers_.size() ? QVariant(headers_[section]) : QVariant();
  }
  return section + 1;
}

QVariant NumberCell(double value) { return std::isnan(value) ? QVariant() : QVariant(value); }

}  // namespace gesim::studio
