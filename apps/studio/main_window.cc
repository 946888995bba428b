#include "main_window.h"

#include <QAction>
#include <QCloseEvent>
#include <QDir>
#include <QDockWidget>
#include <QFile>
#include <QFileDialog>
#include <QFileInfo>
#include <QLabel>
#include <QPixmap>
#include <QScrollArea>
#include <QSplitter>
#include <QStatusBar>
#include <QTabWidget>
#include <QToolBar>
#include <QVBoxLayout>
#include <exception>

#include "animation_controller.h"
#include "design_study_panel.h"
#include "element_dialog.h"
#include "execution_panel.h"
#include "gesim/output/trajectory_file.h"
#include "graph_view.h"
#include "group_tree.h"
#include "mechanism_panel.h"
#include "mechanism_view.h"
#include "messages_panel.h"
#include "new_model.h"
#include "results_browser.h"
#include "scenario_form.h"
#include "scripts_form.h"
#include "view_state.h"

namespace gesim::studio {

MainWindow::MainWindow(QWidget* parent)
    : QMainWindow(parent),
      group_tree_(new GroupTree),
      scripts_form_(new ScriptsForm(&document_)),
      graph_view_(new GraphView),
      mechanism_(new MechanismPanel),
      messages_(new MessagesPanel),
      work_area_(new QTabWidget),
      results_browser_(new ResultsBrowser),
      check_state_(new QLabel) {
  setObjectName("mainWindow");
  work_area_->addTab(group_tree_, tr("Groups"));
  work_area_->addTab(scripts_form_, tr("Scripts && config"));
  work_area_->addTab(new ScenarioForm(&document_), tr("Scenario"));
  work_area_->addTab(results_browser_, tr("Results"));
  connect(results_browser_, &ResultsBrowser::Message, this,
          [this](const QString& m) { statusBar()->showMessage(m, 10000); });

  auto* top = new QSplitter(Qt::Horizontal);
  top->setObjectName("topSplitter");  // named: the view-state file keeps its sizes
  top->addWidget(work_area_);
  // The DAG and the mechanism side by side (one splitter, so the top one keeps its two sizes).
  auto* views = new QSplitter(Qt::Horizontal);
  views->setObjectName("viewSplitter");
  views->addWidget(graph_view_);
  views->addWidget(mechanism_);
  views->setStretchFactor(0, 2);
  views->setStretchFactor(1, 3);
  top->addWidget(views);
  top->setStretchFactor(0, 2);
  top->setStretchFactor(1, 3);
  // The first layout (the view-state file keeps the user's): the mechanism gets the most room.
  top->setSizes({440, 840});
  views->setSizes({320, 520});
  auto* main = new QSplitter(Qt::Vertical);
  main->setObjectName("mainSplitter");
  main->addWidget(top);
  main->addWidget(messages_);
  main->setStretchFactor(0, 4);
  main->setStretchFactor(1, 1);
  setCentralWidget(main);
  statusBar()->addPermanentWidget(check_state_);

  close_question_ = [this](const QString& name) {
    return QMessageBox::question(
        this, tr("gesim-studio"), tr("%1 has unsaved changes. Save them?").arg(name),
        QMessageBox::Save | QMessageBox::Discard | QMessageBox::Cancel, QMessageBox::Save);
  };
  save_path_question_ = [this] {
    return QFileDialog::getSaveFileName(this, tr("Save model"), document_.path(),
                                        tr("gesim models (*.yaml *.yml)"));
  };
  delete_question_ = [this](const QString& path) {
    return QMessageBox::question(this, tr("gesim-studio"),
                                 tr("Delete %1 and its view state from the disk?").arg(path),
                                 QMessageBox::Yes | QMessageBox::Cancel,
                                 QMessageBox::Cancel) == QMessageBox::Yes;
  };

  BuildActions();
  // Execution: a bottom dock beside the Messages panel; its Run button is the Execute action.
  execution_ = new ExecutionPanel;
  execution_->SetRunAction(execute_);
  auto* execution_dock = new QDockWidget(tr("Execution"), this);
  execution_dock->setObjectName("executionDock");
  execution_dock->setWidget(execution_);
  addDockWidget(Qt::BottomDockWidgetArea, execution_dock);
  connect(execution_, &ExecutionPanel::RunningChanged, this,
          [this](bool running) { execute_->setEnabled(!running && last_check_.coherent()); });
  connect(execution_, &ExecutionPanel::RunFinished, this, &MainWindow::ShowResults);
  // Design study: a dock tabbed with the Execution one, studying the document as edited.
  design_study_ = new DesignStudyPanel;
  design_study_->set_source([this](std::string* file, model::Model* model) {
    *file = document_.path().toStdString();
    *model = document_.model();
    return true;
  });
  auto* study_dock = new QDockWidget(tr("Design study"), this);
  study_dock->setObjectName("designStudyDock");
  // In a scroll area: the form, the table and the plot need more height than the dock has
  // when it shares the window's bottom with the Execution panel.
  auto* study_scroll = new QScrollArea;
  study_scroll->setWidgetResizable(true);
  study_scroll->setWidget(design_study_);
  study_dock->setWidget(study_scroll);
  addDockWidget(Qt::BottomDockWidgetArea, study_dock);
  tabifyDockWidget(execution_dock, study_dock);
  execution_dock->raise();
  // Selecting a group anywhere selects it everywhere.
  connect(group_tree_, &GroupTree::GroupSelected, graph_view_, &GraphView::SelectGroup);
  connect(graph_view_, &GraphView::GroupSelected, group_tree_, &GroupTree::SelectGroup);
  connect(graph_view_, &GraphView::GroupSelected, this,
          [this] { work_area_->setCurrentWidget(group_tree_); });
  connect(messages_, &MessagesPanel::GroupRequested, this, [this](const QString& group) {
    work_area_->setCurrentWidget(group_tree_);
    group_tree_->SelectGroup(group);
    graph_view_->SelectGroup(group);
  });
  // The element at fault itself; GroupRequested (next) then keeps it, as its group is selected.
  connect(messages_, &MessagesPanel::ElementRequested, this, [this](const QString& element) {
    work_area_->setCurrentWidget(group_tree_);
    group_tree_->SelectElement(element);
  });
  // The mechanism view selects like a message does: the element itself, then its group.
  connect(mechanism_->view(), &MechanismView::ElementSelected, this,
          [this](const QString& element) {
            work_area_->setCurrentWidget(group_tree_);
            group_tree_->SelectElement(element);
          });
  connect(group_tree_, &QTreeWidget::itemSelectionChanged, this, [this] {
    const std::optional<ElementRef> element = group_tree_->SelectedElement();
    mechanism_->view()->Highlight(element ? QString::fromStdString(element->name) : QString());
  });
  connect(mechanism_, &MechanismPanel::Message, this,
          [this](const QString& m) { statusBar()->showMessage(m, 10000); });
  // The animation's time is the trajectory chart's cursor, and a click on the chart sets it.
  connect(mechanism_, &MechanismPanel::TimeChanged, results_browser_,
          &ResultsBrowser::SetTrajectoryCursor);
  connect(results_browser_, &ResultsBrowser::TrajectoryTimeClicked, this,
          [this](double t) { mechanism_->animation()->SetTime(t); });
  connect(scripts_form_, &ScriptsForm::Problem, this,
          [this](const QString& m) { statusBar()->showMessage(m, 8000); });
  connect(&document_, &Document::changed, this, &MainWindow::DocumentChanged);
  resize(1280, 800);
  DocumentChanged();
}

// The document is a member and the views are children (deleted after the members): cut the
// document's signals first so that no view hears from a document that is going.
MainWindow::~MainWindow() { document_.disconnect(); }

void MainWindow::BuildActions() {
  auto* bar = addToolBar(tr("Model"));
  bar->setObjectName("toolbar");
  bar->setToolButtonStyle(Qt::ToolButtonTextOnly);
  auto add = [this, bar](QAction*& action, const QString& text, const char* name,
                         QKeySequence::StandardKey key) {
    action = bar->addAction(text);
    action->setObjectName(name);
    if (key != QKeySequence::UnknownKey) action->setShortcut(key);
  };
  add(new_, tr("New"), "actionNew", QKeySequence::New);
  add(open_, tr("Open"), "actionOpen", QKeySequence::Open);
  add(save_, tr("Save"), "actionSave", QKeySequence::Save);
  add(save_as_, tr("Save As"), "actionSaveAs", QKeySequence::SaveAs);
  bar->addSeparator();
  undo_ = document_.undo_stack()->createUndoAction(this, tr("Undo"));
  undo_->setShortcut(QKeySequence::Undo);
  redo_ = document_.undo_stack()->createRedoAction(this, tr("Redo"));
  redo_->setShortcut(QKeySequence::Redo);
  bar->addAction(undo_);
  bar->addAction(redo_);
  bar->addSeparator();
  add(check_, tr("Check"), "actionCheck", QKeySequence::UnknownKey);
  add(execute_, tr("Execute"), "actionExecute", QKeySequence::UnknownKey);
  execute_->setToolTip(tr("Run the model (enabled when it is coherent)"));
  bar->addSeparator();
  add(add_, tr("Add\u2026"), "actionAdd", QKeySequence::UnknownKey);
  add_->setToolTip(
      tr("Add a parameter, point, vector, constraint, driver, group, connection or "
         "output"));
  add(edit_, tr("Edit\u2026"), "actionEdit", QKeySequence::UnknownKey);
  edit_->setToolTip(tr("Edit the element selected in the Groups tab in place (one undo step)"));
  connect(edit_, &QAction::triggered, this, [this] { EditSelected(); });
  add(remove_, tr("Remove"), "actionRemove", QKeySequence::UnknownKey);
  remove_->setToolTip(tr("Remove the element selected in the Groups tab"));
  add(delete_model_, tr("Delete model"), "actionDeleteModel", QKeySequence::UnknownKey);
  add(decompose_, tr("Decompose"), "actionDecompose", QKeySequence::UnknownKey);
  decompose_->setToolTip(
      tr("Replace the groups by the finest DAG of square groups found from the equations (one "
         "undo step)"));
  connect(decompose_, &QAction::triggered, this,
          [this] { ApplyEdit(Decompose(document_.model())); });
  connect(add_, &QAction::triggered, this, [this] {
    AddElementDialog dialog(document_.model(), this);
    dialog.SetGroup(group_tree_->SelectedGroup());
    if (dialog.exec() == QDialog::Accepted) ApplyEdit(dialog.result());
  });
  connect(remove_, &QAction::triggered, this, &MainWindow::RemoveSelected);
  connect(delete_model_, &QAction::triggered, this, &MainWindow::DeleteModel);

  connect(new_, &QAction::triggered, this, [this] {
    NewModelDialog dialog(this);
    if (dialog.exec() == QDialog::Accepted) NewModel(dialog.choice());
  });
  connect(open_, &QAction::triggered, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, tr("Open model"), QString(),
                                                      tr("gesim models (*.yaml *.yml)"));
    if (!path.isEmpty()) OpenFile(path);
  });
  connect(save_, &QAction::triggered, this, [this] { Save(); });
  connect(save_as_, &QAction::triggered, this, [this] {
    const QString path = save_path_question_();
    if (!path.isEmpty()) SaveAs(path);
  });
  connect(check_, &QAction::triggered, this, &MainWindow::CheckAndAssemble);
  connect(execute_, &QAction::triggered, this, &MainWindow::Execute);
}

bool MainWindow::Execute() {
  if (!last_check_.coherent() || execution_->running()) return false;
  // Relative paths (database, out folder) start at the model file: a never-saved model is
  // saved first. A modified one runs as edited (the worker takes a copy of the model).
  if (document_.path().isEmpty() && !Save()) return false;
  if (!execution_->Start(document_.model(), document_.path())) return false;
  statusBar()->showMessage(tr("Running %1").arg(document_.DisplayName()), 5000);
  return true;
}

bool MainWindow::NewModel(const QString& choice) {
  if (!MaybeDiscard()) return false;
  try {
    document_.Reset(MakeNewModel(choice), choice != kEmptyChoice);
    graph_view_->SetNodePositions({});
    mechanism_->ShowModel(document_.model(), true);
  } catch (const std::exception& e) {
    ShowError(QString::fromStdString(e.what()));
    return false;
  }
  return true;
}

bool MainWindow::OpenFile(const QString& path) {
  if (!MaybeDiscard()) return false;
  QString error;
  if (!document_.Open(path, &error)) {
    ShowError(error);
    return false;
  }
  // The side file never blocks opening: a broken one is reported and the default layout used.
  ViewState view;
  if (!LoadViewState(path, &view, &error)) statusBar()->showMessage(error, 15000);
  ApplyViewState(view, this, graph_view_);
  mechanism_->ShowModel(document_.model(), true);
  return true;
}

bool MainWindow::Save() {
  if (document_.path().isEmpty()) {
    const QString path = save_path_question_();
    return !path.isEmpty() && SaveAs(path);
  }
  return SaveAs(document_.path());
}

bool MainWindow::SaveAs(const QString& path) {
  QString error;
  if (!document_.SaveAs(path, &error)) {
    ShowError(error);
    return false;
  }
  statusBar()->showMessage(tr("Saved %1").arg(path), 5000);
  if (!SaveViewState(path, CaptureViewState(*this, *graph_view_), &error)) {
    statusBar()->showMessage(tr("Saved %1, but not its view state: %2").arg(path, error), 15000);
  }
  return true;
}

bool MainWindow::MaybeDiscard() {
  if (!document_.modified()) return true;
  switch (close_question_(document_.DisplayName())) {
    case QMessageBox::Save:
      return Save();
    case QMessageBox::Discard:
      return true;
    default:
      return false;
  }
}

void MainWindow::Check() {
  last_check_ = document_.Check();
  messages_->ShowCheck(last_check_, document_.model());
  int errors = 0;
  for (const auto& d : last_check_.diagnostics) {
    errors += d.severity == Diagnostic::Severity::kError ? 1 : 0;
  }
  const bool coherent = last_check_.coherent();
  // The paper's application marks a model ready for execution only when it is coherent.
  execute_->setEnabled(coherent && (execution_ == nullptr || !execution_->running()));
  check_state_->setText(coherent ? tr("coherent: ready for execution")
                                 : tr("incoherent: %1 error(s)").arg(errors));
}

void MainWindow::CheckAndAssemble() {
  Check();
  if (!last_check_.coherent() || document_.model().is_synthetic()) return;
  QString error;
  if (!mechanism_->ShowAssembled(&error)) statusBar()->showMessage(error, 15000);
}

void MainWindow::DocumentChanged() {
  setWindowTitle(document_.DisplayName() + QStringLiteral("[*] \u2014 gesim-studio"));
  setWindowModified(document_.modified());
  save_->setEnabled(true);
  group_tree_->ShowModel(document_.model());
  graph_view_->ShowModel(document_.model());
  mechanism_->ShowModel(document_.model());
  Check();
}

void MainWindow::ShowError(const QString& message) {
  statusBar()->showMessage(message, 15000);
  if (isVisible()) QMessageBox::warning(this, tr("gesim-studio"), message);
}

bool MainWindow::SaveScreenshot(const QString& path) { return grab().save(path, "PNG"); }

void MainWindow::ShowResults(const QString& database_path, const QString& out_dir) {
  QString error;
  if (!database_path.isEmpty() && !results_browser_->OpenDatabase(database_path, &error)) {
    ShowError(error);
  }
  // The run's trajectory.csv or trajectory.h5 (the newer, should an older run have left both).
  const QString trajectory =
      out_dir.isEmpty() ? QString()
                        : QString::fromStdString(output::FindTrajectory(out_dir.toStdString()));
  if (!trajectory.isEmpty()) {
    if (!results_browser_->ShowTrajectory(trajectory, &error)) ShowError(error);
    // The mechanism view animates the same file (a synthetic scenario writes none).
    if (!mechanism_->LoadTrajectory(trajectory, &error)) ShowError(error);
  } else if (!out_dir.isEmpty()) {
    results_browser_->ClearTrajectory();  // an earlier run's trajectory is not this run's
    mechanism_->ClearTrajectory();
  }
  work_area_->setCurrentWidget(results_browser_);
}

bool MainWindow::ApplyEdit(const ActionResult& result) {
  QString error;
  if (!ApplyAction(&document_, result, &error)) {
    ShowError(error);
    return false;
  }
  statusBar()->showMessage(QString::fromStdString(result.summary), 5000);
  return true;
}

bool MainWindow::RemoveSelected() {
  const std::optional<ElementRef> element = group_tree_->SelectedElement();
  if (!element) {
    ShowError(
        tr("Remove: select an element (a group, point, constraint, ...) in the Groups tab "
           "first"));
    return false;
  }
  return ApplyEdit(RemoveElement(document_.model(), *element));
}

bool MainWindow::EditSelected(const std::function<bool(AddElementDialog*)>& answer) {
  const std::optional<ElementRef> element = group_tree_->SelectedElement();
  if (!element) {
    ShowError(
        tr("Edit: select an element (a parameter, group, connection, point, constraint, ...) "
           "in the Groups tab first"));
    return false;
  }
  AddElementDialog dialog(document_.model(), this);
  if (!dialog.SetEditing(*element)) {
    ShowError(tr("Edit: the model has no %1 %2 (a group drawn but not written in the file is "
                 "the default)")
                  .arg(QString::fromUtf8(ToString(element->kind)),
                       QString::fromStdString(element->name)));
    return false;
  }
  const bool accepted = answer ? answer(&dialog) : dialog.exec() == QDialog::Accepted;
  return accepted && dialog.result().ok() && ApplyEdit(dialog.result());
}

bool MainWindow::DeleteModel() {
  const QString path = document_.path();
  if (path.isEmpty()) {
    ShowError(tr("Delete model: this model was never saved, so there is no file to delete"));
    return false;
  }
  if (!delete_question_(path)) return false;
  QFile file(path);
  if (file.exists() && !file.remove()) {
    ShowError(tr("Delete model: cannot remove %1: %2").arg(path, file.errorString()));
    return false;
  }
  QFile::remove(ViewStatePath(path));
  document_.Reset(MakeNewModel(kEmptyChoice), false);
  graph_view_->SetNodePositions({});
  mechanism_->ShowModel(document_.model(), true);
  statusBar()->showMessage(tr("Deleted %1").arg(path), 8000);
  return true;
}

void MainWindow::closeEvent(QCloseEvent* event) {
  if (MaybeDiscard()) {
    event->accept();
  } else {
    event->ignore();
  }
}

}  // namespace gesim::studio
