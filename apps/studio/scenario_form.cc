#include "scenario_form.h"

#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QSpinBox>
#include <QVBoxLayout>
#include <algorithm>

#include "document.h"

namespace gesim::studio {

namespace {

// Merge ids: consecutive edits of one field are one undo step. Apart from ScriptsForm's (1..7).
enum MergeId { kTEnd = 101, kTIncr, kNumSg, kDimT, kDimSg, kSparsity, kNIntIter, kPattern, kSeed };

using Pattern = model::Scenario::Pattern;
constexpr Pattern kPatterns[] = {Pattern::kRandom, Pattern::kBanded, Pattern::kBlock};

QSpinBox* Counter(QWidget* parent, const char* name, int low, int high) {
  auto* box = new QSpinBox(parent);
  box->setObjectName(name);
  box->setRange(low, high);
  return box;
}

QDoubleSpinBox* Seconds(QWidget* parent, const char* name) {
  auto* box = new QDoubleSpinBox(parent);
  box->setObjectName(name);
  box->setDecimals(6);
  box->setRange(1e-6, 1e6);
  box->setSuffix(" s");
  return box;
}

}  // namespace

ScenarioForm::ScenarioForm(Document* document, QWidget* parent)
    : QWidget(parent),
      document_(document),
      t_end_(Seconds(this, "tEnd")),
      t_incr_(Seconds(this, "tIncr")),
      scenario_(new QGroupBox(tr("Synthetic scenario (the paper's Table 1)"), this)),
      num_sg_(Counter(this, "numSG", 0, 100000)),
      dim_t_(Counter(this, "dimT", 1, 100000)),
      dim_sg_(Counter(this, "dimSG", 1, 100000)),
      sparsity_(Counter(this, "sparsity", 0, 99)),
      n_int_iter_(Counter(this, "nIntIter", 1, 100000)),
      pattern_(new QComboBox(this)),
      seed_(Counter(this, "seed", 0, 2147483647)) {
  scenario_->setObjectName("scenarioBox");
  pattern_->setObjectName("pattern");
  pattern_->addItems({"random", "banded", "block"});
  sparsity_->setSuffix(tr(" % zeros"));

  auto* time = new QGroupBox(tr("Time span"), this);
  auto* time_layout = new QFormLayout(time);
  time_layout->addRow(tr("tEnd"), t_end_);
  time_layout->addRow(tr("tIncr"), t_incr_);
  auto* scenario_layout = new QFormLayout(scenario_);
  scenario_layout->addRow(tr("numSG (structural groups)"), num_sg_);
  scenario_layout->addRow(tr("dimT (terminal size)"), dim_t_);
  scenario_layout->addRow(tr("dimSG (structural size)"), dim_sg_);
  scenario_layout->addRow(tr("Sparsity"), sparsity_);
  scenario_layout->addRow(tr("nIntIter"), n_int_iter_);
  scenario_layout->addRow(tr("Pattern"), pattern_);
  scenario_layout->addRow(tr("Seed"), seed_);
  auto* layout = new QVBoxLayout(this);
  layout->addWidget(time);
  layout->addWidget(scenario_);
  layout->addStretch();

  connect(t_end_, &QDoubleSpinBox::valueChanged, this,
          [this] { CommitTime(kTEnd, tr("Set tEnd")); });
  connect(t_incr_, &QDoubleSpinBox::valueChanged, this,
          [this] { CommitTime(kTIncr, tr("Set tIncr")); });
  const auto scenario_field = [this](QSpinBox* box, int merge_id, const QString& what) {
    connect(box, &QSpinBox::valueChanged, this,
            [this, merge_id, what] { CommitScenario(merge_id, what); });
  };
  scenario_field(num_sg_, kNumSg, tr("Set numSG"));
  scenario_field(dim_t_, kDimT, tr("Set dimT"));
  scenario_field(dim_sg_, kDimSg, tr("Set dimSG"));
  scenario_field(sparsity_, kSparsity, tr("Set sparsity"));
  scenario_field(n_int_iter_, kNIntIter, tr("Set nIntIter"));
  scenario_field(seed_, kSeed, tr("Set seed"));
  connect(pattern_, &QComboBox::currentIndexChanged, this,
          [this] { CommitScenario(kPattern, tr("Set pattern")); });
  connect(document_, &Document::changed, this, &ScenarioForm::Refresh);
  Refresh();
}

void ScenarioForm::Refresh() {
  refreshing_ = true;
  const model::Model& m = document_->model();
  t_end_->setValue(m.settings.t_end.value);
  t_incr_->setValue(m.settings.t_incr.value);
  scenario_->setVisible(m.scenario.has_value());
  if (m.scenario) {
    const model::Scenario& s = *m.scenario;
    num_sg_->setValue(s.num_sg);
    dim_t_->setValue(s.dim_t);
    dim_sg_->setValue(s.dim_sg);
    sparsity_->setValue(s.sparsity);
    n_int_iter_->setValue(s.n_int_iter);
    for (int k = 0; k < 3; ++k) {
      if (kPatterns[k] == s.pattern) pattern_->setCurrentIndex(k);
    }
    seed_->setValue(static_cast<int>(s.seed));
  }
  refreshing_ = false;
}

void ScenarioForm::CommitTime(int merge_id, const QString& what) {
  if (refreshing_) return;
  model::Model after = document_->model();
  after.settings.t_end = t_end_->value();
  after.settings.t_incr = t_incr_->value();
  document_->Edit(after, what, merge_id);
}

void ScenarioForm::CommitScenario(int merge_id, const QString& what) {
  if (refreshing_ || !document_->model().scenario) return;
  model::Model after = document_->model();
  model::Scenario& s = *after.scenario;
  s.num_sg = num_sg_->value();
  s.dim_t = dim_t_->value();
  s.dim_sg = dim_sg_->value();
  s.sparsity = sparsity_->value();
  s.n_int_iter = n_int_iter_->value();
  s.pattern = kPatterns[std::max(0, pattern_->currentIndex())];
  s.seed = static_cast<unsigned>(seed_->value());
  document_->Edit(after, what, merge_id);
}

}  // namespace gesim::studio
