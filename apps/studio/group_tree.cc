#include "group_tree.h"

#include <QHeaderView>
#include <QSignalBlocker>
#include <QTreeWidgetItemIterator>
#include <set>

#include "gesim/core/text.h"
#include "group_graph.h"

namespace gesim::studio {
namespace {

constexpr int kKindRole = Qt::UserRole + 1;  // ToString(ElementKind) of an element item
constexpr int kNameRole = Qt::UserRole + 2;  // the element's name

void MarkElement(QTreeWidgetItem* item, ElementKind kind, const std::string& name) {
  item->setData(0, kKindRole, QString(ToString(kind)));
  item->setData(0, kNameRole, QString::fromStdString(name));
}

void AddItem(QTreeWidgetItem* parent, ElementKind kind, const std::string& name,
             const QString& detail) {
  auto* c = new QTreeWidgetItem(parent);
  c->setText(0, QString::fromStdString(name));
  c->setText(1, detail.isEmpty() ? QString(ToString(kind))
                                 : QString(ToString(kind)) + QStringLiteral(" (") + detail + ")");
  MarkElement(c, kind, name);
}

// An item for a point, vector, constraint or driver, with its kind looked up in the model; a
// name the model lacks (an incoherent group) is shown as such.
void AddElementItem(QTreeWidgetItem* parent, const model::Model& m, const std::string& name) {
  if (const model::Point* p = m.FindPoint(name)) {
    AddItem(parent, ElementKind::kPoint, name, p->fixed ? QStringLiteral("fixed") : QString());
  } else if (const model::Vector* v = m.FindVector(name)) {
    AddItem(parent, ElementKind::kVector, name, v->fixed ? QStringLiteral("fixed") : QString());
  } else if (const model::Constraint* c = m.FindConstraint(name)) {
    AddItem(parent, ElementKind::kConstraint, name, ToString(c->kind));
  } else if (const model::Driver* d = m.FindDriver(name)) {
    AddItem(parent, ElementKind::kDriver, name, ToString(d->kind));
  } else {
    auto* missing = new QTreeWidgetItem(parent);
    missing->setText(0, QString::fromStdString(name));
    missing->setText(1, QObject::tr("(no such element)"));
    missing->setData(0, kNameRole, QString::fromStdString(name));
  }
}

}  // namespace

GroupTree::GroupTree(QWidget* parent) : QTreeWidget(parent) {
  setObjectName("groupTree");
  setColumnCount(2);
  setHeaderLabels({tr("Group"), tr("Contents")});
  header()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  connect(this, &QTreeWidget::itemSelectionChanged, this, [this] {
    if (!updating_) emit GroupSelected(SelectedGroup());
  });
}

// The base classes' destructors remove the items (and their selection) after this one has run.
GroupTree::~GroupTree() { blockSignals(true); }

void GroupTree::ShowModel(const model::Model& model) {
  const QString selected = SelectedGroup();
  const std::optional<ElementRef> selected_element = SelectedElement();
  updating_ = true;
  clear();
  const GroupGraph graph = GroupGraphOf(model);
  std::set<std::string> grouped;
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const GroupNode& node = graph.nodes[i];
    auto* item = new QTreeWidgetItem(this);
    const QString name = QString::fromStdString(node.name);
    item->setText(0, name);
    item->setData(0, Qt::UserRole, name);
    // The global group is no element; a group of the default scenario DAG is one (removing it
    // writes out the others, model_actions.h).
    if (!node.implicit || model.is_synthetic()) MarkElement(item, ElementKind::kGroup, node.name);
    std::vector<std::string> after;
    for (const auto& [from, to] : graph.edges) {
      if (to == static_cast<int>(i)) after.push_back(graph.nodes[from].name);
    }
    auto child = [item](const QString& key, const QString& value) {
      auto* c = new QTreeWidgetItem(item);
      c->setText(0, key);
      c->setText(1, value);
    };
    if (model.is_synthetic()) {
      item->setText(1, tr("%1 x %2, %3% zeros").arg(node.size).arg(node.size).arg(node.sparsity));
      child(tr("routines"), QString::fromStdString(Join(node.routines)));
    } else {
      item->setText(
          1, tr("%1 coordinates, %2 equations").arg(node.coordinates).arg(node.equation_count));
      for (const auto& u : node.unknowns) AddElementItem(item, model, u);
      for (const auto& e : node.equations) AddElementItem(item, model, e);
      grouped.insert(node.unknowns.begin(), node.unknowns.end());
      grouped.insert(node.equations.begin(), node.equations.end());
    }
    child(tr("after"),
          after.empty() ? tr("(none: solved first)") : QString::fromStdString(Join(after)));
    if (node.implicit) item->setToolTip(0, tr("not written in the file: the default"));
    if (name == selected && !selected_element) item->setSelected(true);
  }

  // Everything that is in no group: parameters, constants, outputs, connections, and the
  // unknowns and equations no group owns yet (an incoherent model, or one being built).
  auto* rest = new QTreeWidgetItem(this);
  rest->setText(0, tr("Model"));
  rest->setText(1, tr("parameters, constants, outputs, connections, elements in no group"));
  for (const auto& p : model.parameters) AddItem(rest, ElementKind::kParameter, p.name, "");
  for (const auto* list : {&model.points, &model.vectors}) {
    for (const auto& p : *list) {
      if (p.fixed || grouped.count(p.name) == 0) AddElementItem(rest, model, p.name);
    }
  }
  for (const auto& c : model.constraints) {
    if (grouped.count(c.name) == 0) AddElementItem(rest, model, c.name);
  }
  for (const auto& d : model.drivers) {
    if (grouped.count(d.name) == 0) AddElementItem(rest, model, d.name);
  }
  for (const auto& o : model.outputs) AddItem(rest, ElementKind::kOutput, o.name, "");
  for (const auto& c : model.connections) {
    AddItem(rest, ElementKind::kConnection, ConnectionName(c.from, c.to), "");
  }

  if (selected_element) {
    for (QTreeWidgetItemIterator it(this); *it; ++it) {
      if ((*it)->data(0, kKindRole).toString() == ToString(selected_element->kind) &&
          (*it)->data(0, kNameRole).toString().toStdString() == selected_element->name) {
        (*it)->setSelected(true);
        break;
      }
    }
  }
  updating_ = false;
}

QString GroupTree::SelectedGroup() const {
  for (QTreeWidgetItem* item : selectedItems()) {
    QTreeWidgetItem* top = item;
    while (top->parent()) top = top->parent();
    return top->data(0, Qt::UserRole).toString();
  }
  return {};
}

void GroupTree::SelectGroup(const QString& name) {
  if (name == SelectedGroup()) return;
  updating_ = true;
  clearSelection();
  for (int i = 0; i < topLevelItemCount(); ++i) {
    QTreeWidgetItem* item = topLevelItem(i);
    if (item->data(0, Qt::UserRole).toString() == name) {
      item->setSelected(true);
      setCurrentItem(item);
      scrollToItem(item);
    }
  }
  updating_ = false;
}

std::optional<ElementRef> GroupTree::SelectedElement() const {
  for (QTreeWidgetItem* item : selectedItems()) {
    ElementRef ref;
    if (!ElementKindFromString(item->data(0, kKindRole).toString().toStdString(), &ref.kind)) {
      return std::nullopt;
    }
    ref.name = item->data(0, kNameRole).toString().toStdString();
    return ref;
  }
  return std::nullopt;
}

QTreeWidgetItem* GroupTree::FindElement(const QString& name) const {
  if (name.isEmpty()) return nullptr;
  for (int i = 0; i < topLevelItemCount(); ++i) {
    if (topLevelItem(i)->data(0, Qt::UserRole).toString() == name) return topLevelItem(i);
  }
  for (QTreeWidgetItemIterator it(const_cast<GroupTree*>(this)); *it; ++it) {
    if ((*it)->parent() != nullptr && (*it)->data(0, kNameRole).toString() == name) return *it;
  }
  return nullptr;
}

bool GroupTree::SelectElement(const QString& name) {
  QTreeWidgetItem* item = FindElement(name);
  if (item == nullptr) return false;
  if (item->isSelected()) return true;
  clearSelection();
  Select(item);
  return true;
}

void GroupTree::Select(QTreeWidgetItem* item) {
  // Selecting an element selects its group everywhere else (the signal carries the group).
  item->setSelected(true);
  setCurrentItem(item);
  if (item->parent() != nullptr) item->parent()->setExpanded(true);
  scrollToItem(item);
}

}  // namespace gesim::studio
