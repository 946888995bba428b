// The view state of a model, kept apart from the model file: where the user moved the graph's
// nodes and how the window was laid out (its geometry, toolbars and docks, splitter sizes). It
// lives in a side file next to the model, MODEL.studio.json, written atomically on Save and read
// on Open, so that the model file stays exactly what model::WriteModelText writes (valid for the
// CLI) and a broken side file can never stop a model from opening.
#ifndef GESIM_APPS_STUDIO_VIEW_STATE_H_
#define GESIM_APPS_STUDIO_VIEW_STATE_H_

#include <QByteArray>
#include <QList>
#include <QPointF>
#include <QString>
#include <map>

class QMainWindow;

namespace gesim::studio {

class GraphView;

struct ViewState {
  std::map<QString, QPointF> node_positions;     // group -> top-left corner of its node
  QByteArray window_geometry;                    // QMainWindow::saveGeometry()
  QByteArray window_state;                       // QMainWindow::saveState()
  std::map<QString, QList<int>> splitter_sizes;  // by the splitter's objectName
};

inline constexpr int kViewStateVersion = 1;

// The side file of the model at `model_path`: MODEL_PATH.studio.json.
QString ViewStatePath(const QString& model_path);

QByteArray ViewStateToJson(const ViewState& state);
// False, with `error` saying what is wrong, when `json` is not a view state of this version.
bool ViewStateFromJson(const QByteArray& json, ViewState* state, QString* error);

// Writes the side file atomically; false, with `error`, when it cannot be written.
bool SaveViewState(const QString& model_path, const ViewState& state, QString* error);
// Reads the side file. Absent: true with an empty state. Unreadable or corrupt: false, with
// `error` naming the file and what to do, and `state` left empty (the model still opens).
bool LoadViewState(const QString& model_path, ViewState* state, QString* error);

// What the window shows now, and back. Splitters are found by objectName among the window's
// children; an unnamed splitter, or a name the window lacks, is skipped.
ViewState CaptureViewState(const QMainWindow& window, const GraphView& graph);
void ApplyViewState(const ViewState& state, QMainWindow* window, GraphView* graph);

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_VIEW_STATE_H_
