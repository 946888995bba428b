#include "messages_panel.h"

#include <QHeaderView>

#include "group_graph.h"

namespace gesim::studio {
namespace {
constexpr int kGroupRole = Qt::UserRole;
}  // namespace

MessagesPanel::MessagesPanel(QWidget* parent) : QTreeWidget(parent) {
  setObjectName("messagesPanel");
  setRootIsDecorated(false);
  setColumnCount(4);
  setHeaderLabels({tr("Line"), tr("Severity"), tr("Element"), tr("Message")});
  header()->setStretchLastSection(true);
  connect(this, &QTreeWidget::itemClicked, this, [this](QTreeWidgetItem* item) {
    const QString group = item->data(kLine, kGroupRole).toString();
    const QString element = item->text(kElement);
    if (!element.isEmpty()) emit ElementRequested(element, group);
    if (!group.isEmpty()) emit GroupRequested(group);
  });
}

void MessagesPanel::ShowCheck(const CheckResult& result, const model::Model& model) {
  clear();
  for (const Diagnostic& d : result.diagnostics) {
    auto* item = new QTreeWidgetItem(this);
    item->setText(kLine, d.line > 0 ? QString::number(d.line) : QStringLiteral("-"));
    item->setData(kLine, Qt::TextAlignmentRole, int(Qt::AlignRight | Qt::AlignVCenter));
    item->setText(kSeverity,
                  d.severity == Diagnostic::Severity::kError ? tr("error") : tr("warning"));
    item->setText(kElement, QString::fromStdString(d.element));
    item->setText(kMessage, QString::fromStdString(d.message));
    QString tip = QString::fromStdString(d.Format(result.checked));
    item->setToolTip(kMessage, tip);
    item->setData(kLine, kGroupRole, QString::fromStdString(GroupOfElement(model, d.element)));
    if (d.severity == Diagnostic::Severity::kError) item->setForeground(kSeverity, Qt::darkRed);
  }
  for (int c = 0; c < kMessage; ++c) resizeColumnToContents(c);
}

void MessagesPanel::Activate(int row) {
  if (QTreeWidgetItem* item = topLevelItem(row)) {
    setCurrentItem(item);
    emit itemClicked(item, kMessage);
  }
}

}  // namespace gesim::studio
