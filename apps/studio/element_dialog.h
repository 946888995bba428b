// The Add dialog (and, SetEditing, the Edit dialog): the kind of element, the group that will own
// it (points, vectors, constraints and drivers) and the element as the model file writes it
// (element_text.h). OK runs the action on the dialog's model; a refusal is shown in the dialog,
// which stays open to fix the text.
#ifndef GESIM_APPS_STUDIO_ELEMENT_DIALOG_H_
#define GESIM_APPS_STUDIO_ELEMENT_DIALOG_H_

#include <QDialog>
#include <optional>

#include "gesim/model/model.h"
#include "model_actions.h"

class QComboBox;
class QLabel;
class QPlainTextEdit;

namespace gesim::studio {

class AddElementDialog : public QDialog {
  Q_OBJECT

 public:
  AddElementDialog(const model::Model& model, QWidget* parent = nullptr);

  void SetKind(ElementKind kind);       // and its template text
  void SetGroup(const QString& group);  // "" none
  void SetText(const QString& text);
  // Turns the dialog into the Edit dialog of `element`: its kind and group fixed, its text as
  // the file writes it; OK replaces it in place (EditElementText). False when the model lacks it
  // (a group of the automatic decomposition is drawn but not written).
  bool SetEditing(const ElementRef& element);
  // Runs the action on the current entries; true when it was done (then result() holds it).
  bool TryAccept();
  const ActionResult& result() const { return result_; }
  QString ErrorText() const;  // the last refusal shown

  void accept() override;  // only when TryAccept() succeeds

 private:
  ElementKind Kind() const;

  model::Model model_;
  QComboBox* kind_;
  QComboBox* group_;
  QPlainTextEdit* text_;
  QLabel* error_;
  ActionResult result_;
  std::optional<ElementRef> editing_;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_ELEMENT_DIALOG_H_
