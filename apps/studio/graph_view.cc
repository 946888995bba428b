#include "graph_view.h"

#include <QBrush>
#include <QFontMetricsF>
#include <QGraphicsRectItem>
#include <QGraphicsScene>
#include <QGraphicsSimpleTextItem>
#include <QMetaObject>
#include <QMouseEvent>
#include <QPainterPath>
#include <QPen>
#include <QPolygonF>
#include <algorithm>
#include <utility>

#include "dag_layout.h"
#include "group_graph.h"

namespace gesim::studio {
namespace {

constexpr double kLayerGap = 90.0;  // vertical distance between layer centres
constexpr double kNodeGap = 24.0;   // horizontal space between nodes of a layer
constexpr double kNodeHeight = 40.0;
constexpr int kNameRole = 0;  // QGraphicsItem::data key holding the group name

}  // namespace

GraphView::GraphView(QWidget* parent) : QGraphicsView(parent), scene_(new QGraphicsScene(this)) {
  setObjectName("graphView");
  setScene(scene_);
  setRenderHint(QPainter::Antialiasing);
  setDragMode(QGraphicsView::ScrollHandDrag);
  connect(scene_, &QGraphicsScene::selectionChanged, this, [this] {
    if (!updating_) emit GroupSelected(SelectedGroup());
  });
}

// The scene is a child, deleted after this destructor: it must not report the selection of the
// items it removes to a view that is no longer a GraphView.
GraphView::~GraphView() { scene_->disconnect(this); }

void GraphView::ShowModel(const model::Model& model) {
  model_ = model;
  Redraw();
}

void GraphView::SetNodePositions(std::map<QString, QPointF> positions) {
  positions_ = std::move(positions);
  Redraw();
}

void GraphView::MoveNode(const QString& name, QPointF top_left) {
  positions_[name] = top_left;
  Redraw();
  emit NodeMoved(name);
}

void GraphView::mouseReleaseEvent(QMouseEvent* event) {
  QGraphicsView::mouseReleaseEvent(event);
  CommitDraggedNodes();
}

bool GraphView::CommitDraggedNodes() {
  // A dragged node has moved from where it was drawn (its pos() is the offset).
  std::vector<std::pair<QString, QPointF>> moved;
  for (QGraphicsItem* item : scene_->items()) {
    if (!item->data(kNameRole).isValid() || item->pos().isNull()) continue;
    const auto* box = static_cast<const QGraphicsRectItem*>(item);
    moved.emplace_back(item->data(kNameRole).toString(), box->rect().topLeft() + item->pos());
  }
  if (moved.empty()) return false;
  for (const auto& [name, at] : moved) positions_[name] = at;
  // Redrawn after the event: the scene must not delete the items it is still delivering to.
  QMetaObject::invokeMethod(
      this,
      [this, moved] {
        Redraw();
        for (const auto& m : moved) emit NodeMoved(m.first);
      },
      Qt::QueuedConnection);
  return true;
}

void GraphView::Redraw() {
  const model::Model& model = model_;
  const QString selected = SelectedGroup();
  updating_ = true;
  scene_->clear();
  const GroupGraph graph = GroupGraphOf(model);
  const DagLayout layout = LayOutDag(static_cast<int>(graph.nodes.size()), graph.edges);

  // Node widths from their labels; each layer centred on x = 0.
  const QFontMetricsF metrics(font());
  std::vector<QString> labels(graph.nodes.size());
  std::vector<double> widths(graph.nodes.size());
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const GroupNode& n = graph.nodes[i];
    labels[i] = QString::fromStdString(n.name) + "\n" +
                (model.is_synthetic()
                     ? QStringLiteral("%1 x %1").arg(n.size)
                     : QStringLiteral("%1 q, %2 eq").arg(n.coordinates).arg(n.equation_count));
    widths[i] =
        std::max(70.0, metrics.boundingRect(QRectF(0, 0, 400, 100), 0, labels[i]).width() + 16.0);
  }
  std::vector<QRectF> rects(graph.nodes.size());
  for (size_t l = 0; l < layout.layers.size(); ++l) {
    double total = 0.0;
    for (int v : layout.layers[l]) total += widths[v] + kNodeGap;
    double x = -total / 2.0;
    for (int v : layout.layers[l]) {
      rects[v] = QRectF(x, static_cast<double>(l) * kLayerGap, widths[v], kNodeHeight);
      x += widths[v] + kNodeGap;
    }
  }
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const auto moved = positions_.find(QString::fromStdString(graph.nodes[i].name));
    if (moved != positions_.end()) rects[i].moveTopLeft(moved->second);
  }

  // Edges under the nodes: bottom centre of `from` to top centre of `to`, with an arrow head;
  // an edge on a cycle (incoherent model) goes in red.
  for (size_t e = 0; e < graph.edges.size(); ++e) {
    const auto [from, to] = graph.edges[e];
    const QPointF a(rects[from].center().x(), rects[from].bottom());
    const QPointF b(rects[to].center().x(), rects[to].top());
    const bool back = layout.back_edge[e];
    const QPen pen(back ? QColor(200, 30, 30) : QColor(90, 90, 90), 1.5);
    QPainterPath path(a);
    path.cubicTo(a + QPointF(0, kLayerGap / 3), b - QPointF(0, kLayerGap / 3), b);
    scene_->addPath(path, pen)->setZValue(-1);
    QPolygonF head;
    head << b << b + QPointF(-5, -9) << b + QPointF(5, -9);
    scene_->addPolygon(head, pen, QBrush(pen.color()))->setZValue(-1);
  }
  for (size_t i = 0; i < graph.nodes.size(); ++i) {
    const QString name = QString::fromStdString(graph.nodes[i].name);
    auto* box = scene_->addRect(
        rects[i], QPen(QColor(40, 70, 120), 1.2),
        QBrush(graph.nodes[i].implicit ? QColor(235, 235, 235) : QColor(220, 232, 250)));
    box->setFlag(QGraphicsItem::ItemIsSelectable);
    box->setFlag(QGraphicsItem::ItemIsMovable);
    box->setData(kNameRole, name);
    box->setToolTip(name);
    auto* text = new QGraphicsSimpleTextItem(labels[i], box);
    const QRectF label = text->boundingRect();
    text->setPos(rects[i].center() - QPointF(label.width() / 2, label.height() / 2));
    if (name == selected) box->setSelected(true);
  }
  scene_->setSceneRect(scene_->itemsBoundingRect().adjusted(-20, -20, 20, 20));
  updating_ = false;
}

QString GraphView::SelectedGroup() const {
  for (QGraphicsItem* item : scene_->selectedItems()) return item->data(kNameRole).toString();
  return {};
}

int GraphView::NodeCount() const {
  int n = 0;
  for (QGraphicsItem* item : scene_->items()) n += item->data(kNameRole).isValid() ? 1 : 0;
  return n;
}

QPointF GraphView::NodeCentre(const QString& name) const {
  for (QGraphicsItem* item : scene_->items()) {
    if (item->data(kNameRole).toString() == name) return item->sceneBoundingRect().center();
  }
  return {-1, -1};
}

void GraphView::SelectGroup(const QString& name) {
  if (name == SelectedGroup()) return;
  updating_ = true;
  scene_->clearSelection();
  for (QGraphicsItem* item : scene_->items()) {
    if (item->data(kNameRole).isValid() && item->data(kNameRole).toString() == name) {
      item->setSelected(true);
      centerOn(item);
    }
  }
  updating_ = false;
}

}  // namespace gesim::studio
