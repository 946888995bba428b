#include "element_dialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QLabel>
#include <QPlainTextEdit>
#include <QVBoxLayout>

#include "element_text.h"
#include "gesim/model/replace_element.h"

namespace gesim::studio {

AddElementDialog::AddElementDialog(const model::Model& model, QWidget* parent)
    : QDialog(parent),
      model_(model),
      kind_(new QComboBox(this)),
      group_(new QComboBox(this)),
      text_(new QPlainTextEdit(this)),
      error_(new QLabel(this)) {
  setObjectName("addElementDialog");
  setWindowTitle(tr("Add an element"));
  for (ElementKind k : kAllElementKinds) kind_->addItem(ToString(k), static_cast<int>(k));
  group_->addItem(tr("(no group)"), QString());
  for (const auto& g : model_.groups) {
    group_->addItem(QString::fromStdString(g.name), QString::fromStdString(g.name));
  }
  error_->setWordWrap(true);
  error_->setStyleSheet("color: darkred");
  text_->setToolTip(
      tr("One item of the section, as the model file writes it "
         "(docs/model-format.md)"));

  auto* form = new QFormLayout;
  form->addRow(tr("Kind"), kind_);
  form->addRow(tr("Group"), group_);
  form->addRow(tr("Element"), text_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
  auto* layout = new QVBoxLayout(this);
  layout->addLayout(form);
  layout->addWidget(error_);
  layout->addWidget(buttons);
  connect(buttons, &QDialogButtonBox::accepted, this, &AddElementDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  connect(kind_, &QComboBox::currentIndexChanged, this, [this] { SetKind(Kind()); });
  SetKind(ElementKind::kPoint);
  resize(560, 240);
}

ElementKind AddElementDialog::Kind() const {
  return static_cast<ElementKind>(kind_->currentData().toInt());
}

void AddElementDialog::SetKind(ElementKind kind) {
  const int index = kind_->findData(static_cast<int>(kind));
  if (index != kind_->currentIndex()) kind_->setCurrentIndex(index);  // comes back here
  text_->setPlainText(QString::fromStdString(ElementTemplate(kind, model_.dimension)));
  // Only unknowns and equations belong to a group.
  group_->setEnabled(kind == ElementKind::kPoint || kind == ElementKind::kVector ||
                     kind == ElementKind::kConstraint || kind == ElementKind::kDriver);
  error_->clear();
}

void AddElementDialog::SetGroup(const QString& group) {
  const int index = group_->findData(group);
  group_->setCurrentIndex(index < 0 ? 0 : index);
}

void AddElementDialog::SetText(const QString& text) { text_->setPlainText(text); }

bool AddElementDialog::SetEditing(const ElementRef& element) {
  const std::string text = model::edit::ElementItemText(model_, element);
  if (text.empty()) return false;
  SetKind(element.kind);
  editing_ = element;
  kind_->setEnabled(false);
  group_->setEnabled(false);  // the element keeps its group
  SetText(QString::fromStdString(text));
  setWindowTitle(
      tr("Edit %1 %2")
          .arg(QString::fromUtf8(ToString(element.kind)), QString::fromStdString(element.name)));
  return true;
}

QString AddElementDialog::ErrorText() const { return error_->text(); }

bool AddElementDialog::TryAccept() {
  const std::string group =
      group_->isEnabled() ? group_->currentData().toString().toStdString() : std::string();
  result_ = editing_ ? EditElementText(model_, *editing_, text_->toPlainText().toStdString())
                     : AddElementText(model_, Kind(), text_->toPlainText().toStdString(), group);
  error_->setText(QString::fromStdString(result_.error));
  return result_.ok();
}

void AddElementDialog::accept() {
  if (TryAccept()) QDialog::accept();
}

}  // namespace gesim::studio
