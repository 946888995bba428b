// The Messages panel: every diagnostic of the last coherence check, with its line, severity,
// element and message (and the hint as a tool tip). Clicking one asks for the element at fault
// itself to be selected (ElementRequested, with its group for the views that show groups only)
// and, as before, for its group (GroupRequested).
#ifndef GESIM_APPS_STUDIO_MESSAGES_PANEL_H_
#define GESIM_APPS_STUDIO_MESSAGES_PANEL_H_

#include <QString>
#include <QTreeWidget>

#include "gesim/model/model.h"
#include "model_checker.h"

namespace gesim::studio {

class MessagesPanel : public QTreeWidget {
  Q_OBJECT

 public:
  enum Column { kLine = 0, kSeverity, kElement, kMessage };

  explicit MessagesPanel(QWidget* parent = nullptr);

  // Shows `result`; `model` resolves each element to the group it belongs to.
  void ShowCheck(const CheckResult& result, const model::Model& model);
  int MessageCount() const { return topLevelItemCount(); }
  // Acts as a click on message `row` (tests and keyboard).
  void Activate(int row);

 signals:
  void GroupRequested(const QString& group);
  // `element` as the diagnostic names it ("" for the whole model); `group` the group it is in.
  void ElementRequested(const QString& element, const QString& group);
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_MESSAGES_PANEL_H_
