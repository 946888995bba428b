// One table of the results browser as a Qt item model: a header and rows of values. The display
// role shows times rounded for reading; the edit role keeps the stored value (for sorting and
// for CSV export, so an exported file holds exactly what the database holds).
#ifndef GESIM_APPS_STUDIO_RESULTS_TABLE_MODEL_H_
#define GESIM_APPS_STUDIO_RESULTS_TABLE_MODEL_H_

#include <QAbstractTableModel>
#include <QList>
#include <QStringList>
#include <QVariant>

namespace gesim::studio {

class ResultsTableModel : public QAbstractTableModel {
  Q_OBJECT

 public:
  using Row = QList<QVariant>;  // a null QVariant is an empty cell (SQL NULL)

  explicit ResultsTableModel(QObject* parent = nullptr);

  // Replaces the whole table; every row has headers.size() values.
  void SetTable(const QStringList& headers, QList<Row> rows);
  const QStringList& headers() const { return headers_; }
  const QList<Row>& rows() const { return rows_; }

  int rowCount(const QModelIndex& parent = QModelIndex()) const override;
  int columnCount(const QModelIndex& parent = QModelIndex()) const override;
  QVariant data(const QModelIndex& index, int role = Qt::DisplayRole) const override;
  QVariant headerData(int section, Qt::Orientation orientation,
                      int role = Qt::DisplayRole) const override;

 private:
  QStringList headers_;
  QList<Row> rows_;
};

// A double as a cell: NaN (not measured) is an empty cell.
QVariant NumberCell(double value);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_RESULTS_TABLE_MODEL_H_
