// The work area's Scenario editor: the time span every model runs (tEnd, tIncr) and, for a
// synthetic model, the numbers of its scenario (the source paper's Table 1: numSG, dimT,
// dimSG, sparsity, nIntIter, and the pattern and seed of its matrices). Every change is one
// undoable edit of the document (consecutive changes of one field merge); the form shows the
// document's values again after undo and redo.
#ifndef GESIM_APPS_STUDIO_SCENARIO_FORM_H_
#define GESIM_APPS_STUDIO_SCENARIO_FORM_H_

#include <QWidget>

class QComboBox;
class QDoubleSpinBox;
class QGroupBox;
class QSpinBox;

namespace gesim::studio {

class Document;

class ScenarioForm : public QWidget {
  Q_OBJECT

 public:
  explicit ScenarioForm(Document* document, QWidget* parent = nullptr);

 public slots:
  void Refresh();  // shows the document's values (no edit is pushed)

 private:
  void CommitTime(int merge_id, const QString& what);
  void CommitScenario(int merge_id, const QString& what);

  Document* document_;
  QDoubleSpinBox* t_end_;
  QDoubleSpinBox* t_incr_;
  QGroupBox* scenario_;  // shown for synthetic models only
  QSpinBox* num_sg_;
  QSpinBox* dim_t_;
  QSpinBox* dim_sg_;
  QSpinBox* sparsity_;
  QSpinBox* n_int_iter_;
  QComboBox* pattern_;
  QSpinBox* seed_;
  bool refreshing_ = false;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_SCENARIO_FORM_H_
