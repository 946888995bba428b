// The work area lists every element as a selectable item, and a message of the Messages panel
// selects the element at fault itself.
#include <gtest/gtest.h>

#include <QFile>
#include <QTreeWidgetItemIterator>

#include "gesim/mechanisms/mechanisms.h"
#include "gesim/model/model_writer.h"
#include "graph_view.h"
#include "group_tree.h"
#include "main_window.h"
#include "messages_panel.h"
#include "studio_test_app.h"

namespace gesim::studio {
namespace {

// Opens `m` from a file, as a user would (the diagnostics then carry the file's lines).
void OpenModel(MainWindow* window, const model::Model& m, const QString& name) {
  const QString path = TempPath(name);
  QFile file(path);
  ASSERT_TRUE(file.open(QIODevice::WriteOnly));
  file.write(model::WriteModelText(m).c_str());
  file.close();
  ASSERT_TRUE(window->OpenFile(path));
}

// The row of the first message about `element`; -1 when none.
int RowAbout(MessagesPanel* panel, const QString& element) {
  for (int i = 0; i < panel->MessageCount(); ++i) {
    if (panel->topLevelItem(i)->text(MessagesPanel::kElement) == element) return i;
  }
  return -1;
}

TEST(ElementSelection, EveryElementIsASelectableItemWithItsKind) {
  EnsureApplication();
  MainWindow window;
  const model::Model m = mechanisms::MakeMechanism("stewart");
  window.document()->Reset(m, true);
  GroupTree* tree = window.group_tree();

  QTreeWidgetItem* b1 = tree->FindElement("B1");
  ASSERT_NE(b1, nullptr);
  EXPECT_EQ(b1->text(1), "point");
  EXPECT_EQ(b1->parent()->text(0), "leg1");
  QTreeWidgetItem* on = tree->FindElement("B1_on_platform");
  ASSERT_NE(on, nullptr);
  EXPECT_EQ(on->text(1), "constraint (linear)");
  QTreeWidgetItem* attitude = tree->FindElement("attitude");
  ASSERT_NE(attitude, nullptr);
  EXPECT_EQ(attitude->text(1), "driver (orientation)");
  EXPECT_EQ(attitude->parent()->text(0), "platform");
  // Constants, outputs and connections are under "Model".
  QTreeWidgetItem* a1 = tree->FindElement("A1");
  ASSERT_NE(a1, nullptr);
  EXPECT_EQ(a1->text(1), "point (fixed)");
  EXPECT_EQ(a1->parent()->text(0), "Model");
  ASSERT_NE(tree->FindElement("leg1_length"), nullptr);
  ASSERT_NE(tree->FindElement(QString::fromStdString(ConnectionName("platform", "leg2"))), nullptr);

  // Every point, vector, constraint, driver, output and connection has exactly one item.
  int items = 0;
  for (QTreeWidgetItemIterator it(tree); *it; ++it) {
    if ((*it)->parent() != nullptr && (*it)->data(0, Qt::UserRole + 1).isValid()) ++items;
  }
  EXPECT_EQ(items, static_cast<int>(m.points.size() + m.vectors.size() + m.constraints.size() +
                                    m.drivers.size() + m.outputs.size() + m.connections.size() +
                                    m.parameters.size()));

  // Selecting an element selects it, and its group in the graph.
  ASSERT_TRUE(tree->SelectElement("D4_on_piston"));
  ASSERT_TRUE(tree->SelectedElement().has_value());
  EXPECT_EQ(tree->SelectedElement()->kind, ElementKind::kConstraint);
  EXPECT_EQ(tree->SelectedElement()->name, "D4_on_piston");
  EXPECT_EQ(tree->SelectedGroup(), "leg4");
  EXPECT_EQ(window.graph_view()->SelectedGroup(), "leg4");
  // A redraw after an edit keeps the element selected.
  window.document()->Edit(
      [&] {
        model::Model changed = window.document()->model();
        changed.description = "changed";
        return changed;
      }(),
      "describe");
  ASSERT_TRUE(tree->SelectedElement().has_value());
  EXPECT_EQ(tree->SelectedElement()->name, "D4_on_piston");
  EXPECT_FALSE(tree->SelectElement("no-such-element"));
}

TEST(ElementSelection, AMessageSelectsTheConstraintAtFault) {
  EnsureApplication();
  model::Model m = mechanisms::MakeMechanism("stewart");
  bool injected = false;
  for (auto& c : m.constraints) {
    if (c.name == "D3_on_piston") {
      c.base = "Z9";  // no such point
      injected = true;
    }
  }
  ASSERT_TRUE(injected);
  MainWindow window;
  OpenModel(&window, m, "stewart-bad-constraint.yaml");
  EXPECT_FALSE(window.last_check().coherent());
  const int row = RowAbout(window.messages(), "D3_on_piston");
  ASSERT_GE(row, 0) << window.messages()->MessageCount() << " messages, none about D3_on_piston";
  window.messages()->Activate(row);
  ASSERT_TRUE(window.group_tree()->SelectedElement().has_value());
  EXPECT_EQ(window.group_tree()->SelectedElement()->kind, ElementKind::kConstraint);
  EXPECT_EQ(window.group_tree()->SelectedElement()->name, "D3_on_piston");
  EXPECT_EQ(window.group_tree()->SelectedGroup(), "leg3");
  EXPECT_EQ(window.graph_view()->SelectedGroup(), "leg3");
}

TEST(ElementSelection, AMessageSelectsThePointAtFault) {
  EnsureApplication();
  model::Model m = mechanisms::MakeMechanism("stewart");
  bool injected = false;
  for (auto& p : m.points) {
    if (p.name == "B5") {
      p.at.pop_back();  // two coordinates in a 3D model
      injected = true;
    }
  }
  ASSERT_TRUE(injected);
  MainWindow window;
  OpenModel(&window, m, "stewart-bad-point.yaml");
  EXPECT_FALSE(window.last_check().coherent());
  const int row = RowAbout(window.messages(), "B5");
  ASSERT_GE(row, 0) << window.messages()->MessageCount() << " messages, none about B5";
  window.messages()->Activate(row);
  ASSERT_TRUE(window.group_tree()->SelectedElement().has_value());
  EXPECT_EQ(window.group_tree()->SelectedElement()->kind, ElementKind::kPoint);
  EXPECT_EQ(window.group_tree()->SelectedElement()->name, "B5");
  EXPECT_EQ(window.graph_view()->SelectedGroup(), "leg5");
}

}  // namespace
}  // namespace gesim::studio
