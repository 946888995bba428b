// The New action: an empty model, a built-in mechanism (mechanisms::BuiltInMechanisms(), with
// its default parameters) or the paper's scenario, as `gesim new NAME` makes them; and the
// dialog that lists those choices.
#ifndef GESIM_APPS_STUDIO_NEW_MODEL_H_
#define GESIM_APPS_STUDIO_NEW_MODEL_H_

#include <QDialog>
#include <QString>
#include <QStringList>

#include "gesim/model/model.h"

class QListWidget;

namespace gesim::studio {

inline constexpr char kEmptyChoice[] = "empty";
inline constexpr char kScenarioChoice[] = "scenario";

// "empty", every built-in mechanism by its registry name, then "scenario".
QStringList NewModelChoices();

// The model of a choice. Throws gesim::ArgumentError for an unknown one (and whatever the
// generator throws).
model::Model MakeNewModel(const QString& choice);

class NewModelDialog : public QDialog {
  Q_OBJECT

 public:
  explicit NewModelDialog(QWidget* parent = nullptr);
  QString choice() const;  // the selected entry's name

 private:
  QListWidget* list_;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_NEW_MODEL_H_
