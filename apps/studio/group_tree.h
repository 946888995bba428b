// The work area's list of groups: each group with its coordinates and equations (a mechanism)
// or its size, sparsity and routines (a scenario), and the groups it follows. Every element is a
// selectable child item with its name and kind (the points, vectors, constraints and drivers
// under the group owning them; parameters, fixed points and vectors, outputs, connections and
// elements in no group under a last top-level item, "Model"), so that actions can remove the
// selected element and the Messages panel can select the element at fault.
#ifndef GESIM_APPS_STUDIO_GROUP_TREE_H_
#define GESIM_APPS_STUDIO_GROUP_TREE_H_

#include <QString>
#include <QTreeWidget>
#include <optional>

#include "gesim/model/model.h"
#include "model_actions.h"

namespace gesim::studio {

class GroupTree : public QTreeWidget {
  Q_OBJECT

 public:
  explicit GroupTree(QWidget* parent = nullptr);
  ~GroupTree() override;

  void ShowModel(const model::Model& model);  // rebuilds the tree, keeping the selected group
  QString SelectedGroup() const;              // "" when none
  // The selected element (a group written in the file counts); nullopt when none, or when the
  // selection is a heading or a group drawn but not written (the default).
  std::optional<ElementRef> SelectedElement() const;
  // The item of an element by name, searched in the order the tree shows them (a group's own
  // name first); nullptr when absent. A diagnostic names its element without its kind, and the
  // namespaces of points and equations may share a name: the first one shown wins.
  QTreeWidgetItem* FindElement(const QString& name) const;

 public slots:
  void SelectGroup(const QString& name);  // no signal back when it is already selected
  // Selects the element `name` itself (a group, a point, a constraint, ...); false when absent.
  bool SelectElement(const QString& name);

 signals:
  void GroupSelected(const QString& name);

 private:
  void Select(QTreeWidgetItem* item);

  bool updating_ = false;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_GROUP_TREE_H_
