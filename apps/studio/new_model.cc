#include "new_model.h"

#include <QDialogButtonBox>
#include <QLabel>
#include <QListWidget>
#include <QVBoxLayout>

#include "gesim/core/argument_error.h"
#include "gesim/core/error.h"
#include "gesim/mechanisms/mechanisms.h"
#include "gesim/synthetic/synthetic_system.h"

namespace gesim::studio {

QStringList NewModelChoices() {
  QStringList out{kEmptyChoice};
  for (const auto& m : mechanisms::BuiltInMechanisms()) out << QString::fromStdString(m.name);
  out << kScenarioChoice;
  return out;
}

model::Model MakeNewModel(const QString& choice) {
  if (choice == kEmptyChoice) {
    model::Model m;
    m.name = "untitled";
    return m;
  }
  if (choice == kScenarioChoice) return synthetic::MakeScenarioModel({});
  for (const auto& m : mechanisms::BuiltInMechanisms()) {
    if (choice.toStdString() == m.name) return mechanisms::MakeMechanism(m.name);
  }
  throw ArgumentError("new model: unknown choice '" + choice.toStdString() + "'; choose one of " +
                      NewModelChoices().join(", ").toStdString());
}

NewModelDialog::NewModelDialog(QWidget* parent) : QDialog(parent), list_(new QListWidget(this)) {
  setWindowTitle(tr("New model"));
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(new QLabel(tr("Start from:"), this));
  list_->setObjectName("newModelChoices");
  const QStringList choices = NewModelChoices();
  for (const QString& c : choices) {
    QString description = tr("an empty model");
    if (c == kScenarioChoice) description = tr("the paper's synthetic scenario (Table 1)");
    for (const auto& m : mechanisms::BuiltInMechanisms()) {
      if (c.toStdString() == m.name) description = QString::fromStdString(m.description);
    }
    auto* item = new QListWidgetItem(c + QStringLiteral(" \u2014 ") + description, list_);
    item->setData(Qt::UserRole, c);
  }
  list_->setCurrentRow(0);
  layout->addWidget(list_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(list_, &QListWidget::itemDoubleClicked, this, &QDialog::accept);
  layout->addWidget(buttons);
}

QString NewModelDialog::choice() const {
  const QListWidgetItem* item = list_->currentItem();
  return item ? item->data(Qt::UserRole).toString() : QString(kEmptyChoice);
}

}  // namespace gesim::studio
