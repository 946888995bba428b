// The main window of gesim-studio: the toolbar (New, Open, Save, Save As, Undo, Redo, Check,
// Execute, Add, Remove, Delete model), the work area (groups with their elements; scripts and
// config; scenario; results), the graph view with the mechanism view beside it, the Messages
// panel and the Execution dock, all showing one Document. The coherence check runs after every
// change; Execute is enabled only while the model is coherent and nothing runs: it runs a copy of
// the model on a worker thread in the Execution dock (execution_panel.h), whose finished runs open
// in the Results tab.
#ifndef GESIM_APPS_STUDIO_MAIN_WINDOW_H_
#define GESIM_APPS_STUDIO_MAIN_WINDOW_H_

#include <QMainWindow>
#include <QMessageBox>
#include <QString>
#include <functional>

#include "document.h"
#include "model_actions.h"
#include "model_checker.h"

class QAction;
class QLabel;
class QTabWidget;

namespace gesim::studio {

class AddElementDialog;
class DesignStudyPanel;
class ExecutionPanel;
class GraphView;
class GroupTree;
class MechanismPanel;
class MessagesPanel;
class ResultsBrowser;
class ScriptsForm;

class MainWindow : public QMainWindow {
  Q_OBJECT

 public:
  // Asked before a modified document is closed or replaced: Save, Discard or Cancel. The
  // default shows a QMessageBox; tests inject their answer.
  using CloseQuestion = std::function<QMessageBox::StandardButton(const QString& document)>;
  // Asked for a file name by Save As (and Save of a never-saved model); "" cancels.
  using SavePathQuestion = std::function<QString()>;
  // Asked by Delete model, with the model file's path: true deletes it.
  using DeleteQuestion = std::function<bool(const QString& path)>;

  explicit MainWindow(QWidget* parent = nullptr);
  ~MainWindow() override;

  Document* document() { return &document_; }
  GroupTree* group_tree() { return group_tree_; }
  GraphView* graph_view() { return graph_view_; }
  MechanismPanel* mechanism() { return mechanism_; }
  MessagesPanel* messages() { return messages_; }
  ScriptsForm* scripts_form() { return scripts_form_; }
  ResultsBrowser* results_browser() { return results_browser_; }
  QAction* execute_action() { return execute_; }
  ExecutionPanel* execution() { return execution_; }
  DesignStudyPanel* design_study() { return design_study_; }
  const CheckResult& last_check() const { return last_check_; }

  void set_close_question(CloseQuestion ask) { close_question_ = std::move(ask); }
  void set_save_path_question(SavePathQuestion ask) { save_path_question_ = std::move(ask); }
  void set_delete_question(DeleteQuestion ask) { delete_question_ = std::move(ask); }

  // The actions' work, callable without dialogs. Each returns false when it did not happen
  // (cancelled, or failed with a message in the status bar and the Messages panel's title).
  bool NewModel(const QString& choice);  // NewModelChoices(); asks first when modified
  bool OpenFile(const QString& path);    // asks first when modified
  bool Save();                           // to the document's file, else Save As
  bool SaveAs(const QString& path);
  bool MaybeDiscard();  // true when the document may go (clean, saved, or discarded)
  void Check();         // runs the coherence check now and shows it
  // The Check action: the coherence check, then, when coherent, the mechanism view shows the
  // assembled configuration at t = 0.
  void CheckAndAssemble();
  // Runs the model in the Execution panel's mode on a worker thread (a copy of the model); a
  // never-saved model is saved first (the save path question). False when nothing started.
  bool Execute();
  // Editing (docs/studio.md "Editing actions"): an action's result becomes one undo step, a
  // refusal a message; Remove takes the element selected in the Groups tab. Delete model asks,
  // then removes the model file and its view-state file and leaves an empty document.
  bool ApplyEdit(const ActionResult& result);
  bool RemoveSelected();
  // Edit…: the element selected in the Groups tab in its dialog (its text as the file writes
  // it; `answer`, for tests, replaces asking); OK replaces it in place, one undo step.
  bool EditSelected(const std::function<bool(AddElementDialog*)>& answer = {});
  bool DeleteModel();

  // Renders the window (at its current size) to a PNG file.
  bool SaveScreenshot(const QString& path);

 public slots:
  // After a run: opens `database_path` in the Results tab (when not empty) and, when
  // out_dir/trajectory.csv exists, charts that trajectory; then shows the Results tab.
  void ShowResults(const QString& database_path, const QString& out_dir);

 protected:
  void closeEvent(QCloseEvent* event) override;

 private:
  void BuildActions();
  void DocumentChanged();
  void ShowError(const QString& message);

  Document document_;
  GroupTree* group_tree_;
  ScriptsForm* scripts_form_;
  GraphView* graph_view_;
  MechanismPanel* mechanism_;
  MessagesPanel* messages_;
  QTabWidget* work_area_;
  ExecutionPanel* execution_ = nullptr;
  DesignStudyPanel* design_study_ = nullptr;
  ResultsBrowser* results_browser_;
  QLabel* check_state_;
  QAction* new_ = nullptr;
  QAction* open_ = nullptr;
  QAction* save_ = nullptr;
  QAction* save_as_ = nullptr;
  QAction* check_ = nullptr;
  QAction* execute_ = nullptr;
  QAction* undo_ = nullptr;
  QAction* redo_ = nullptr;
  CheckResult last_check_;
  CloseQuestion close_question_;
  SavePathQuestion save_path_question_;
  DeleteQuestion delete_question_;
  QAction* add_ = nullptr;
  QAction* remove_ = nullptr;
  QAction* edit_ = nullptr;
  QAction* decompose_ = nullptr;
  QAction* delete_model_ = nullptr;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_MAIN_WINDOW_H_
