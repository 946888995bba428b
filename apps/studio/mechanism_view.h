// The mechanism view: the model drawn in space (mechanism_scene.h, mechanism_painter.h) through
// a camera the user turns (left drag: orbit; right or middle drag, or shift + left: pan; wheel:
// zoom; FitView, SetView for the standard views). A planar model is seen in its plane and does
// not orbit. The element under the mouse shows its name; a click emits ElementSelected with
// the element's name, as the Messages panel's ElementRequested does, and Highlight shows the
// element selected elsewhere; a right click that does not drag asks for the context menu. ShowModel
// follows every edit; SetPositions moves the points (the assembled configuration, a frame of an
// animation). Render draws it into an image of any size.
#ifndef GESIM_APPS_STUDIO_MECHANISM_VIEW_H_
#define GESIM_APPS_STUDIO_MECHANISM_VIEW_H_

#include <QImage>
#include <QPoint>
#include <QString>
#include <QWidget>
#include <vector>

#include "camera.h"
#include "gesim/model/mechanism_positions.h"
#include "gesim/model/model.h"
#include "mechanism_scene.h"

namespace gesim::studio {

class MechanismView : public QWidget {
  Q_OBJECT

 public:
  explicit MechanismView(QWidget* parent = nullptr);
  ~MechanismView() override;

  // Redraws `model` at its file's positions (initial guesses). The camera stays unless the
  // view was empty or `fit` is set, then it frames the model (a planar one from the top).
  void ShowModel(const model::Model& model, bool fit = false);
  // Moves the points and vectors (the model's order; a list of another size is ignored).
  void SetPositions(const model::MechanismPositions& positions);
  const model::MechanismPositions& positions() const { return positions_; }
  const MechanismScene& scene() const { return scene_; }

  // Traced points' paths (a coupler curve), drawn under the mechanism; {} clears them.
  void SetTraces(std::vector<std::vector<model::Vec3>> traces);
  const std::vector<std::vector<model::Vec3>>& traces() const { return traces_; }

  const Camera& camera() const { return camera_; }
  void SetCamera(const Camera& camera);  // keeps the widget's size
  void FitView();
  void SetView(StandardView view);  // then fits

  // The widget pixel where the named point (or a vector's tip, a joint's point) is drawn;
  // (-1, -1) when it is not in the view.
  QPointF PixelOf(const QString& name) const;
  QString ElementAt(QPointF pixel) const;
  const QString& highlighted() const { return highlight_; }
  const QString& hovered() const { return hover_; }

  // The view as an image of `size` pixels (the camera's picture scaled to fit it).
  QImage Render(QSize size) const;

 public slots:
  void Highlight(const QString& name);  // "" clears

 signals:
  void ElementSelected(const QString& name);
  // A right click that did not drag, on `name` ("" : on nothing), at the screen point `at`.
  void ContextRequested(const QString& name, QPoint at);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;
  void wheelEvent(QWheelEvent* event) override;
  void leaveEvent(QEvent* event) override;

 private:
  void Paint(QPainter* painter, const Camera& camera) const;

  MechanismScene scene_;
  model::MechanismPositions positions_;
  std::vector<std::vector<model::Vec3>> traces_;
  Camera camera_;
  double arrow_length_ = 0.1;
  QString highlight_;
  QString hover_;
  std::string model_name_;
  QPoint press_at_;
  QPoint last_at_;
  Qt::MouseButton dragging_ = Qt::NoButton;
  bool moved_ = false;
  // Framed by Fit or a standard view and not turned since: a resize frames it again (the first
  // layout of the window, a moved splitter).
  bool framed_ = false;
};

}  // namespace gesim::studio

#endif  // GESIM_APPS_STUDIO_MECHANISM_VIEW_H_
