// The graph view: the DAG of the model's groups, laid out in layers (dag_layout.h) top to
// bottom, redrawn whenever the model changes. Selecting a node selects its group everywhere.
// The user may drag nodes: a moved node keeps its place (NodePositions(), saved in the view-state
// file beside the model, view_state.h) through every redraw until the positions are reset.
#ifndef GESIM_APPS_STUDIO_GRAPH_VIEW_H_
#define GESIM_APPS_STUDIO_GRAPH_VIEW_H_

#include <QGraphicsView>
#include <QPointF>
#include <QString>
#include <map>

#include "gesim/model/model.h"

class QGraphicsScene;

namespace gesim::studio {

class GraphView : public QGraphicsView {
  Q_OBJECT

 public:
  explicit GraphView(QWidget* parent = nullptr);
  ~GraphView() override;

  void ShowModel(const model::Model& model);
  QString SelectedGroup() const;
  int NodeCount() const;  // nodes drawn (tests)
  // The scene position of a group's node centre (tests); (-1, -1) when absent.
  QPointF NodeCentre(const QString& name) const;

  // The nodes the user moved: group name -> top-left corner in the scene. Set (or cleared, with
  // {}) when a document is opened or made; moving a node (a drag, or MoveNode) adds to it.
  const std::map<QString, QPointF>& NodePositions() const { return positions_; }
  void SetNodePositions(std::map<QString, QPointF> positions);
  // What a drag of node `name` to `top_left` does (tests); redraws.
  void MoveNode(const QString& name, QPointF top_left);
  // The end of a drag (mouseReleaseEvent): every node the drag moved keeps its new place; the
  // redraw (edges to the new places) follows from the event loop. False when nothing moved.
  bool CommitDraggedNodes();

 public slots:
  void SelectGroup(const QString& name);

 signals:
  void GroupSelected(const QString& name);
  void NodeMoved(const QString& name);

 protected:
  // A drag ends here: the moved nodes keep their new places and the edges are redrawn to them.
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  void Redraw();

  QGraphicsScene* scene_;
  bool updating_ = false;
  model::Model model_;  // what is drawn, for redraws after a move
  std::map<QString, QPointF> positions_;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_GRAPH_VIEW_H_
