#include "mechanism_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "mechanism_painter.h"

namespace gesim::studio {

MechanismView::MechanismView(QWidget* parent) : QWidget(parent) {
  setObjectName("mechanismView");
  setMouseTracking(true);
  setMinimumSize(200, 150);
  setFocusPolicy(Qt::ClickFocus);
  camera_.width = width();
  camera_.height = height();
  camera_.SetView(StandardView::kIso);
}

MechanismView::~MechanismView() = default;

void MechanismView::ShowModel(const model::Model& model, bool fit) {
  const bool was_empty = scene_.empty();
  const bool was_planar = scene_.dimension == 2;
  scene_ = BuildScene(model);
  positions_ = model::InitialPositions(model);
  if (scene_.empty()) positions_ = {};
  arrow_length_ = ArrowLength(positions_);
  traces_.clear();
  const bool other_model = model.name != model_name_;
  model_name_ = model.name;
  if (fit || was_empty || other_model || was_planar != (scene_.dimension == 2)) {
    SetView(scene_.dimension == 2 ? StandardView::kTop : StandardView::kIso);
  }
  update();
}

void MechanismView::SetPositions(const model::MechanismPositions& positions) {
  if (positions.points.size() != positions_.points.size() ||
      positions.vectors.size() != positions_.vectors.size()) {
    return;
  }
  positions_ = positions;
  update();
}

void MechanismView::SetTraces(std::vector<std::vector<model::Vec3>> traces) {
  traces_ = std::move(traces);
  update();
}

void MechanismView::SetCamera(const Camera& camera) {
  framed_ = false;
  camera_ = camera;
  camera_.width = width();
  camera_.height = height();
  update();
}

void MechanismView::FitView() {
  camera_.width = width();
  camera_.height = height();
  // The points and the arrows' tips, as drawn.
  std::vector<Vec3> drawn = positions_.points;
  for (const auto& a : scene_.arrows) {
    if (a.vector >= static_cast<int>(positions_.vectors.size())) continue;
    const Vec3 base = a.anchor >= 0 && a.anchor < static_cast<int>(positions_.points.size())
                          ? positions_.points[a.anchor]
                          : Vec3{0.0, 0.0, 0.0};
    const Vec3& v = positions_.vectors[a.vector];
    drawn.push_back({base[0] + arrow_length_ * v[0], base[1] + arrow_length_ * v[1],
                     base[2] + arrow_length_ * v[2]});
  }
  if (drawn.empty()) drawn = {{-1.0, -1.0, 0.0}, {1.0, 1.0, 0.0}};
  camera_.FitPoints(drawn, 24.0);
  framed_ = true;
  update();
}

void MechanismView::SetView(StandardView view) {
  // A planar model lies in its xy plane: only the top view shows it.
  camera_.SetView(scene_.dimension == 2 ? StandardView::kTop : view);
  FitView();
}

QPointF MechanismView::PixelOf(const QString& name) const {
  const std::string n = name.toStdString();
  for (std::size_t i = 0; i < scene_.points.size() && i < positions_.points.size(); ++i) {
    if (scene_.points[i].name == n) {
      const Projected p = camera_.Project(positions_.points[i]);
      return {p.x, p.y};
    }
  }
  for (const auto& j : scene_.joints) {
    if (j.name == n && j.point < static_cast<int>(positions_.points.size())) {
      const Projected p = camera_.Project(positions_.points[j.point]);
      return {p.x, p.y};
    }
  }
  return {-1, -1};
}

QString MechanismView::ElementAt(QPointF pixel) const {
  return studio::ElementAt(scene_, positions_, camera_, arrow_length_, pixel);
}

void MechanismView::Paint(QPainter* painter, const Camera& camera) const {
  PaintOptions options;
  options.highlight = highlight_;
  options.hover = hover_;
  options.traces = traces_;
  options.arrow_length = arrow_length_;
  painter->setRenderHint(QPainter::Antialiasing, true);
  PaintMechanism(painter, scene_, positions_, camera, options);
  if (scene_.empty()) {
    painter->setPen(Qt::darkGray);
    painter->drawText(QRect(0, 0, camera.width, camera.height), Qt::AlignCenter,
                      tr("No mechanism to draw (a synthetic scenario, or an empty model)"));
  }
}

QImage MechanismView::Render(QSize size) const {
  QImage image(size, QImage::Format_ARGB32);
  Camera camera = camera_;
  camera.width = size.width();
  camera.height = size.height();
  // The same picture, scaled so the widget's view fits the image.
  const double fx = camera_.width > 0 ? double(size.width()) / camera_.width : 1.0;
  const double fy = camera_.height > 0 ? double(size.height()) / camera_.height : 1.0;
  camera.scale = camera_.scale * std::min(fx, fy);
  QPainter painter(&image);
  Paint(&painter, camera);
  return image;
}

void MechanismView::Highlight(const QString& name) {
  if (name == highlight_) return;
  highlight_ = name;
  update();
}

void MechanismView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  Paint(&painter, camera_);
}

void MechanismView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  camera_.width = width();
  camera_.height = height();
  if (framed_) FitView();
}

void MechanismView::mousePressEvent(QMouseEvent* event) {
  press_at_ = last_at_ = event->position().toPoint();
  dragging_ = event->button();
  if (dragging_ == Qt::LeftButton && (event->modifiers() & Qt::ShiftModifier)) {
    dragging_ = Qt::MiddleButton;  // shift + left pans
  }
  moved_ = false;
}

void MechanismView::mouseMoveEvent(QMouseEvent* event) {
  const QPoint at = event->position().toPoint();
  if (dragging_ != Qt::NoButton) {
    const QPoint d = at - last_at_;
    last_at_ = at;
    if ((at - press_at_).manhattanLength() > 3) moved_ = true;
    if (!moved_) return;
    framed_ = false;
    if (dragging_ == Qt::LeftButton && scene_.dimension != 2) {
      camera_.Orbit(-0.01 * d.x(), 0.01 * d.y());
    } else {
      camera_.Pan(d.x(), d.y());
    }
    update();
    return;
  }
  const QString under = ElementAt(event->position());
  if (under != hover_) {
    hover_ = under;
    setToolTip(hover_);
    if (!hover_.isEmpty()) QToolTip::showText(event->globalPosition().toPoint(), hover_, this);
    update();
  }
}

void MechanismView::mouseReleaseEvent(QMouseEvent* event) {
  const bool click = dragging_ == Qt::LeftButton && !moved_;
  const bool context = dragging_ == Qt::RightButton && !moved_;  // a right drag pans instead
  dragging_ = Qt::NoButton;
  if (context) {
    emit ContextRequested(ElementAt(event->position()), event->globalPosition().toPoint());
    return;
  }
  if (!click) return;
  const QString under = ElementAt(event->position());
  if (under.isEmpty()) return;
  Highlight(under);
  emit ElementSelected(under);
}

void MechanismView::wheelEvent(QWheelEvent* event) {
  const double steps = event->angleDelta().y() / 120.0;
  if (steps == 0.0) return;
  framed_ = false;
  camera_.Zoom(std::pow(1.15, steps), event->position().x(), event->position().y());
  update();
}

void MechanismView::leaveEvent(QEvent* event) {
  QWidget::leaveEvent(event);
  if (!hover_.isEmpty()) {
    hover_.clear();
    update();
  }
}

}  // namespace gesim::studio
